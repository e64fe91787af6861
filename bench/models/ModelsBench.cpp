// Speed of the contrastive encoders at inference (eval mode, InferenceMode), on the process's intra-op threads.
#include "models/M2SNet.h"

#include "core/Threads.h"

#include <benchmark/benchmark.h>

using namespace ictus;

namespace
{
void musicEncoder60s (benchmark::State& state)
{
    setThreadCount (int (state.range (0)));
    torch::manual_seed (1);
    MusicEncoder encoder;
    encoder->eval();
    encoder->useChannelsLast (state.range (1) != 0); // 0: the reference's layout; 1: generate's default
    c10::InferenceMode inference;
    const auto mel = torch::rand ({ 1, 5400, 128 });
    for (auto _ : state)
        benchmark::DoNotOptimize (encoder->forward (mel));
    state.counters["mel_frames_per_s"] =
        benchmark::Counter (5400.0 * double (state.iterations()), benchmark::Counter::kIsRate);
    state.counters["realtime_factor"] =
        benchmark::Counter (60.0 * double (state.iterations()), benchmark::Counter::kIsRate);
}

void motionEncoder1800 (benchmark::State& state)
{
    setThreadCount (int (state.range (0)));
    torch::manual_seed (2);
    MotionEncoder encoder;
    encoder->eval();
    c10::InferenceMode inference;
    const auto motion = torch::rand ({ 1, 1800, 13, 2 });
    for (auto _ : state)
        benchmark::DoNotOptimize (encoder->forward (motion));
    state.counters["motion_frames_per_s"] =
        benchmark::Counter (1800.0 * double (state.iterations()), benchmark::Counter::kIsRate);
}
} // namespace

BENCHMARK (musicEncoder60s)
    ->ArgsProduct ({ { 2 }, { 0, 1 } })
    ->ArgNames ({ "threads", "channels_last" })
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime (2.0);
BENCHMARK (motionEncoder1800)->Arg (2)->Unit (benchmark::kMillisecond)->UseRealTime()->MinTime (1.0);
BENCHMARK_MAIN();
