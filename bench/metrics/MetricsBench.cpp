// Beat tracking on 60 s of mel, and FGD (paper protocol) on 294 clips x (64, 1800) features.
#include "core/Threads.h"
#include "beats/Beats.h"
#include "metrics/MotionBeats.h"
#include "metrics/Metrics.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

namespace
{

/** 60 s of a 90 Hz mel: 128 BPM bursts over noise (deterministic). */
ictus::MelFrames benchMel()
{
    ictus::MelFrames mel;
    mel.frames = 5400;
    mel.values.resize (5400u * 128u);
    std::mt19937 rng (1);
    std::uniform_real_distribution<float> noise (0.0f, 0.2f);
    for (auto& v : mel.values)
        v = noise (rng);
    for (double t = 0.3; t < 60.0; t += 60.0 / 128.0)
        for (int d = 0; d < 10 && int (t * 90) + d < 5400; ++d)
            for (int b = 0; b < 128; ++b)
                mel.values[std::size_t (int (t * 90) + d) * 128 + std::size_t (b)] += float (0.8 * std::exp (-d / 4.0));
    return mel;
}

/** 294 clips of (64, 1800) float32 features, correlated over time like encoder output. */
ictus::ClipTensors benchFeatures (int64_t seed)
{
    torch::manual_seed (uint64_t (seed));
    ictus::ClipTensors clips;
    for (int i = 0; i < 294; ++i)
        clips.push_back (torch::cumsum (torch::randn ({ 64, 1800 }), 1) * 0.05 + torch::randn ({ 64, 1 }));
    return clips;
}

void BM_MusicBeats60s (benchmark::State& state)
{
    ictus::setThreadCount();
    const auto mel = benchMel();
    std::size_t beats = 0;
    for (auto _ : state)
        beats = ictus::musicBeats (mel).frames.size();
    state.counters["beats"] = double (beats);
}
BENCHMARK (BM_MusicBeats60s)->Unit (benchmark::kMillisecond);

void BM_MotionBeats60s (benchmark::State& state)
{
    std::vector<float> xy (1800u * 26u);
    std::mt19937 rng (2);
    std::normal_distribution<float> step (0.0f, 0.01f);
    for (std::size_t i = 26; i < xy.size(); ++i)
        xy[i] = xy[i - 26] + step (rng);
    ictus::Motion motion { 1800, xy };
    for (auto _ : state)
        benchmark::DoNotOptimize (ictus::motionBeats (motion).frames.size());
}
BENCHMARK (BM_MotionBeats60s)->Unit (benchmark::kMillisecond);

void BM_FgdPaper294x64x1800 (benchmark::State& state)
{
    ictus::setThreadCount();
    const auto real = benchFeatures (3), generated = benchFeatures (4);
    double distance = 0.0;
    for (auto _ : state)
        distance = ictus::fgdPaper (real, generated).distance;
    state.counters["fgd"] = distance;
}
BENCHMARK (BM_FgdPaper294x64x1800)->Unit (benchmark::kSecond)->Iterations (2);

void BM_FrechetOnly1800 (benchmark::State& state)
{
    ictus::setThreadCount();
    const auto a = ictus::fitGaussian (ictus::stackRows (benchFeatures (5)));
    const auto b = ictus::fitGaussian (ictus::stackRows (benchFeatures (6)));
    for (auto _ : state)
        benchmark::DoNotOptimize (ictus::frechetDistance (a, b).distance);
}
BENCHMARK (BM_FrechetOnly1800)->Unit (benchmark::kSecond)->Iterations (2);

void BM_FgdCorrected294x64 (benchmark::State& state)
{
    ictus::setThreadCount();
    const auto real = benchFeatures (3), generated = benchFeatures (4);
    for (auto _ : state)
        benchmark::DoNotOptimize (ictus::fgdCorrected (real, generated).distance);
}
BENCHMARK (BM_FgdCorrected294x64)->Unit (benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
