// bench_generate: 60 s of music conducted, as a user waits for it (issue 29's target: 3 s from process start to the
// .npy and .json written). The music is the bundled example looped to 60 s, written once as a WAV file.
//   BM_GenerateProcess : `ictus generate --audio 60s.wav --duration 60` as a new process, start to exit (the
//                        figure the target is about), with the bundled model or ICTUS_BENCH_MODEL=a checkpoint.
//   BM_Load            : Conductor::load (the checkpoint read, the model built, its weights loaded).
//   BM_Listen          : Conductor::listen of the 60 s file (decode, resample, mel).
//   BM_Generate        : Conductor::generate of that Music; counters: steps, windows' share of the time
//                        (first_step_s: beats and the first window's condition, before the first denoising step).
#include "audio/AudioDecoder.h"
#include "ictus/Conductor.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace ictus;
namespace fs = std::filesystem;

namespace
{
using Clock = std::chrono::steady_clock;

std::string benchModel()
{
    const char* m = std::getenv ("ICTUS_BENCH_MODEL");
    return m != nullptr && *m != '\0' ? m : ICTUS_BUNDLED_MODEL;
}

void put (std::ofstream& out, uint32_t value, int bytes)
{
    for (int i = 0; i < bytes; ++i)
        out.put (char ((value >> (8 * i)) & 0xff));
}

/** The example looped to 60 s as 16-bit mono WAV at its own rate, written once. */
std::string sixtySeconds()
{
    static const std::string path = []
    {
        const auto p = (fs::temp_directory_path() / "ictus-bench-60s.wav").string();
        const auto audio = decodeMono (ICTUS_EXAMPLE_AUDIO);
        const auto frames = uint32_t (60 * audio.sampleRate);
        std::ofstream out (p, std::ios::binary);
        out << "RIFF";
        put (out, 36 + 2 * frames, 4);
        out << "WAVEfmt ";
        put (out, 16, 4), put (out, 1, 2), put (out, 1, 2), put (out, uint32_t (audio.sampleRate), 4);
        put (out, uint32_t (audio.sampleRate) * 2, 4), put (out, 2, 2), put (out, 16, 2);
        out << "data";
        put (out, 2 * frames, 4);
        for (uint32_t i = 0; i < frames; ++i)
        {
            const float s = std::max (-1.0f, std::min (1.0f, audio.samples[i % audio.samples.size()]));
            put (out, uint32_t (uint16_t (int16_t (s * 32767.0f))), 2);
        }
        return p;
    }();
    return path;
}

double since (Clock::time_point start)
{
    return std::chrono::duration<double> (Clock::now() - start).count();
}
} // namespace

static void BM_GenerateProcess (benchmark::State& state)
{
    const auto audio = sixtySeconds();
    const auto out = fs::temp_directory_path() / "ictus-bench-out";
    const std::string command = std::string (ICTUS_CLI) + " generate --audio " + audio + " --out " + out.string()
                                + " --duration 60 --model " + benchModel() + " > /dev/null 2>&1";
    for (auto _ : state)
        if (std::system (command.c_str()) != 0)
            state.SkipWithError (("failed: " + command).c_str());
    state.SetLabel (fs::path (benchModel()).filename().string());
}
BENCHMARK (BM_GenerateProcess)->Iterations (3)->Unit (benchmark::kSecond)->UseRealTime();

static void BM_Load (benchmark::State& state)
{
    for (auto _ : state)
        benchmark::DoNotOptimize (Conductor::load (benchModel()));
}
BENCHMARK (BM_Load)->Iterations (3)->Unit (benchmark::kMillisecond)->UseRealTime();

static void BM_Listen (benchmark::State& state)
{
    const auto audio = sixtySeconds();
    for (auto _ : state)
        benchmark::DoNotOptimize (Conductor::listen (audio, Request()));
}
BENCHMARK (BM_Listen)->Iterations (3)->Unit (benchmark::kMillisecond)->UseRealTime();

static void BM_Generate (benchmark::State& state)
{
    auto conductor = Conductor::load (benchModel());
    const auto music = Conductor::listen (sixtySeconds(), Request());
    double firstStep = 0.0;
    for (auto _ : state)
    {
        const auto start = Clock::now();
        bool first = true;
        benchmark::DoNotOptimize (conductor->generate (music, Request(),
                                                       [&] (double)
                                                       {
                                                           if (first)
                                                               firstStep += since (start), first = false;
                                                       }));
    }
    state.counters["first_step_s"] = firstStep / double (state.iterations());
    state.counters["steps"] = conductor->stepsFor (Request());
    state.counters["guidance"] = conductor->guidanceFor (Request());
    state.SetLabel (conductor->modelId());
}
BENCHMARK (BM_Generate)->Iterations (3)->Unit (benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
