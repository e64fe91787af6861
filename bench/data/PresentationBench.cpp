// bench_presentation: presentMotion (Savitzky-Golay 19/5, then limbs held) on a whole piece, as the plugin runs it
// on its message thread each time the worker extends the motion (ShownMotion) and as `ictus generate` runs it once.
#include "ictus/Presentation.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

using namespace ictus;

namespace
{
/** A conductor-like test motion: a rest pose with slow sinusoidal wandering and a little per-frame noise. */
Motion wanderingMotion (int frames)
{
    Motion m;
    m.frames = frames;
    m.xy.resize (std::size_t (frames) * layout::joints * layout::coords);
    std::mt19937 rng (7);
    std::normal_distribution<float> noise (0.0f, 0.002f);
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < layout::joints; ++j)
            for (int c = 0; c < layout::coords; ++c)
            {
                const float rest = c == 0 ? 0.5f + 0.03f * float (j % 5 - 2) : 0.75f - 0.04f * float (j);
                m.xy[(std::size_t (f) * layout::joints + std::size_t (j)) * 2 + std::size_t (c)] =
                    rest + 0.02f * std::sin (0.1f * float (f) + float (j + c)) + noise (rng);
            }
    return m;
}

void BM_PresentMotion (benchmark::State& state)
{
    const int minutes = int (state.range (0));
    const auto motion = wanderingMotion (minutes * 60 * layout::motionFps);
    for (auto _ : state)
        benchmark::DoNotOptimize (presentMotion (motion, Presentation {}));
    state.counters["frames"] = motion.frames;
    state.counters["time_per_frame"] = benchmark::Counter (
        double (motion.frames), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert,
        benchmark::Counter::kIs1000);
}
} // namespace

BENCHMARK (BM_PresentMotion)->Arg (1)->Arg (10)->Arg (60)->Unit (benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
