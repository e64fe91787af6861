// What a beat-phase model pays per piece to find its condition's beats: librosa's tracker (the model without a beat
// network) against the beat network with its Viterbi beat and bar decoders (the bundled model's size: 48 channels,
// 8 layers), on 1, 10 and 60 minutes of a click-like mel. Random network weights: the decoders' cost does not depend
// on what they decode.
#include "core/Threads.h"
#include "diffusion/DiffusionModel.h"

#include <benchmark/benchmark.h>

#include <cmath>

using namespace ictus;

namespace
{
MelFrames clickMel (int minutes)
{
    MelFrames m;
    m.frames = minutes * 60 * 90;
    m.values.resize (std::size_t (m.frames) * 128);
    for (int f = 0; f < m.frames; ++f)
        for (int b = 0; b < 128; ++b)
            m.values[std::size_t (f) * 128 + std::size_t (b)] =
                (f % 45 == 0 ? 0.9f : 0.2f) + 0.05f * std::sin (0.1f * f + b);
    return m;
}

DiffusionModel barPhaseModel (bool network)
{
    DiffusionModelConfig c;
    c.beatPhase = c.barPhase = true;
    if (network)
        c.beatNet = BeatNetConfig { 48, 8, 5, 0.1 };
    c.denoiser.layers = 1;
    c.denoiser.musicFeats = c.conditionWidth();
    torch::manual_seed (1);
    DiffusionModel m (c);
    m->eval();
    return m;
}

void BM_PieceBeats (benchmark::State& state)
{
    setThreadCount();
    auto model = barPhaseModel (state.range (0) == 1);
    const auto mel = clickMel (int (state.range (1)));
    for (auto _ : state)
        benchmark::DoNotOptimize (model->pieceFeatures (mel));
    state.SetLabel (state.range (0) == 1 ? "beat network + Viterbi" : "librosa tracker");
}
BENCHMARK (BM_PieceBeats)
    ->ArgNames ({ "network", "minutes" })
    ->Args ({ 0, 1 })
    ->Args ({ 1, 1 })
    ->Args ({ 0, 10 })
    ->Args ({ 1, 10 })
    ->Args ({ 1, 60 })
    ->Unit (benchmark::kMillisecond)
    ->Iterations (1);
} // namespace

BENCHMARK_MAIN();
