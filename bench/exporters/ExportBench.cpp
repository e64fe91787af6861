// Exporter speed: MP4 of 60 s at 1280x720 with stereo audio (target >= 5x real time, under 12 s on 2 cores),
// glTF of an hour of motion (108,000 frames), and the painter's cost per 1280x720 frame (the plugin editor's paint).
#include "ConductorPainter.h"
#include "GltfExporter.h"
#include "RawExporter.h"
#include "TestMotion.h"
#include "VideoExporter.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

using namespace ictus;

namespace
{
std::string tempFile (const char* name)
{
    return std::string ("/tmp/ictus-bench-") + std::to_string (::getpid()) + "-" + name;
}

/** CPU seconds used by the whole process so far, every thread (the machine is shared: wall time varies with load). */
double processCpuSeconds()
{
    rusage usage {};
    ::getrusage (RUSAGE_SELF, &usage);
    return double (usage.ru_utime.tv_sec + usage.ru_stime.tv_sec)
           + 1e-6 * double (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

const char* presets[] = { "superfast", "veryfast", "ultrafast" }; // the default first

double megabytes (const std::string& path)
{
    struct stat info;
    return ::stat (path.c_str(), &info) == 0 ? info.st_size / 1e6 : 0.0;
}

void Mp4SixtySeconds720pWithAudio (benchmark::State& state)
{
    const Motion motion = test::conductingMotion (1800);
    std::vector<float> music (std::size_t (60 * 44100) * 2);
    for (std::size_t i = 0; i < music.size() / 2; ++i)
        music[2 * i] = music[2 * i + 1] = 0.2f * float (std::sin (2 * M_PI * 220.0 * double (i) / 44100));
    VideoOptions options;
    options.preset = presets[state.range (0)];
    const bool withAudio = state.range (1) != 0;
    options.showElapsed = true;
    options.beatTimes = { 1.0, 2.0, 3.0 };
    const std::string path = tempFile ("60s.mp4");
    const double cpuBefore = processCpuSeconds();
    for (auto _ : state)
        exportVideo (path, motion, withAudio ? VideoAudio { music.data(), music.size() / 2, 2, 44100 } : VideoAudio {},
                     options);
    state.counters["cpu_s"] = processCpuSeconds() - cpuBefore;
    state.counters["realtime_x"] = benchmark::Counter (60.0 * double (state.iterations()), benchmark::Counter::kIsRate);
    state.counters["MB"] = megabytes (path);
    std::remove (path.c_str());
}

void GltfOneHour (benchmark::State& state)
{
    const Motion motion = test::conductingMotion (108000);
    const std::string path = tempFile (state.range (0) ? "hour.glb" : "hour.gltf");
    for (auto _ : state)
        exportGltf (path, motion);
    state.counters["MB"] = megabytes (path);
    std::remove (path.c_str());
    if (! state.range (0))
        std::remove ((path.substr (0, path.size() - 5) + ".bin").c_str());
}

void CsvOneHour (benchmark::State& state)
{
    const Motion motion = test::conductingMotion (108000);
    const std::string path = tempFile ("hour.csv");
    for (auto _ : state)
        exportCsv (path, motion);
    state.counters["MB"] = megabytes (path);
    std::remove (path.c_str());
}

void PaintFrame (benchmark::State& state)
{
    const Motion motion = test::conductingMotion (120);
    PixelImage image (int (state.range (0)), int (state.range (1)));
    const ConductorPainter painter;
    PainterOverlay overlay;
    overlay.elapsed = "0:03.1";
    double frame = 30;
    for (auto _ : state)
    {
        painter.paint (image, motion, frame, overlay);
        frame = frame > 110 ? 30 : frame + 0.5;
        benchmark::ClobberMemory();
    }
}
} // namespace

BENCHMARK (Mp4SixtySeconds720pWithAudio)
    ->Args ({ 0, 1 })
    ->Args ({ 1, 1 })
    ->Args ({ 2, 1 })
    ->Args ({ 0, 0 })
    ->Unit (benchmark::kSecond)
    ->Iterations (1)
    ->UseRealTime();
BENCHMARK (GltfOneHour)->Arg (1)->Arg (0)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime();
BENCHMARK (CsvOneHour)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime();
BENCHMARK (PaintFrame)->Args ({ 1280, 720 })->Args ({ 600, 600 })->Unit (benchmark::kMillisecond);

BENCHMARK_MAIN();
