// The paper preset on this machine, batch 1: one denoiser call on 1800 frames (conditional, as in the sampler's
// inner loop) with GFLOP/s, and a whole 50-step guided generation of 60 s of music (music encoder included), in
// fixed-mode windows of 900 trained frames and in one faithful-B2 window of 1800. Random weights (timing only).
// A third argument of denoiserCall, 1, is the split stylization (the music's part of each scale and shift computed
// once per condition, not in the call). The second argument asks for the stylization products in bfloat16 (what ictus
// generate and the plugin use where the CPU multiplies bfloat16 natively; counter bf16 says whether it was granted).
// Calls run as the sampler runs them (ScopedBlasThreading: libtorch's pool at one thread, OpenBLAS at all cores).
// stylizationGemm is the call's largest matrix products alone (one per layer, each small enough for malloc to
// reuse its output); unconditionalCall is a call whose stylization is one row (the unconditional condition has no
// frames), so together they split a conditional call's time.
#include "core/Threads.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "diffusion/DiffusionModel.h"
#include "diffusion/LongForm.h"

#include <benchmark/benchmark.h>

#include <cstdlib>

using namespace ictus;

namespace
{
/** Multiply-adds x 2 of one denoiser call on T frames (everything but the O(1) time embedding). */
double denoiserFlops (const DenoiserConfig& c, double T)
{
    const double D = c.latent, E = c.timeEmbed(), F = c.ffn, d = double (c.latent) / c.heads, L = c.layers;
    const double embRows = c.splitStylization ? 1.0 : T; // split: the music's part is the condition's, not the call's
    const double styl = embRows * E * 2 * D * 2 * 3 * L + 3 * L * T * D * D * 2;
    const double sa = 3 * T * D * D * 2 + 2 * T * D * d * 2;
    const double ca = T * D * D * 2 + T * D * d * 2;
    const double ffn = 2 * T * D * F * 2;
    return styl + L * (sa + ca + ffn) + T * 26 * D * 2 * 2;
}

/** The paper preset with random weights, or its split-stylization variant (DenoiserConfig::splitStylization). */
DiffusionModel& paperModel (bool split = false)
{
    const auto make = [] (bool splitStylization)
    {
        DiffusionModelConfig config;
        config.denoiser.splitStylization = splitStylization;
        auto* r = new DiffusionModel (config);
        torch::manual_seed (1);
        torch::NoGradGuard noGrad;
        for (auto& p : (*r)->denoiser->parameters())
            p.copy_ (torch::randn_like (p) * 0.05);
        (*r)->eval();
        return r;
    };
    static DiffusionModel* perFrame = make (false);
    static DiffusionModel* splitModel = make (true);
    return split ? *splitModel : *perFrame;
}

void denoiserCall (benchmark::State& state)
{
    setThreadCount();
    auto& m = paperModel (state.range (2) != 0);
    const int T = static_cast<int> (state.range (0));
    torch::NoGradGuard noGrad;
    auto cond = m->denoiser->encode (torch::randn ({ 1, T, 64 }));
    auto x = torch::randn ({ 1, T, 26 });
    auto t = torch::tensor ({ int64_t (500) });
    const bool bfloat16 = m->denoiser->useBfloat16Stylization (state.range (1) != 0);
    ScopedBlasThreading blasFirst;     // as the sampler runs it
    m->denoiser->forward (x, t, cond); // warm-up: fused weights, allocator
    for (auto _ : state)
        benchmark::DoNotOptimize (m->denoiser->forward (x, t, cond));
    const double flops = denoiserFlops (m->config.denoiser, T);
    state.counters["GFLOP"] = flops / 1e9;
    state.counters["GFLOP/s"] = benchmark::Counter (flops, benchmark::Counter::kIsIterationInvariantRate,
                                                    benchmark::Counter::kIs1000); // per wall second (UseRealTime)
    state.counters["intra_op"] = torch::get_num_threads(); // libtorch's pool; OpenBLAS keeps its own threads
    state.counters["bf16"] = bfloat16; // the stylization products in bfloat16 (granted on native-bfloat16 CPUs only)
    state.counters["split"] = double (state.range (2)); // the music's part of the stylization computed once (encode)
    m->denoiser->useBfloat16Stylization (false);
}

void unconditionalCall (benchmark::State& state)
{
    setThreadCount();
    auto& m = paperModel();
    torch::NoGradGuard noGrad;
    auto cond = m->denoiser->unconditional (1);
    auto x = torch::randn ({ 1, 1800, 26 });
    auto t = torch::tensor ({ int64_t (500) });
    ScopedBlasThreading blasFirst;
    for (auto _ : state)
        benchmark::DoNotOptimize (m->denoiser->forward (x, t, cond));
}

void generate60s (benchmark::State& state)
{
    setThreadCount();
    auto& m = paperModel();
    auto mel = torch::rand ({ 5400, 128 });
    LongFormOptions o;
    o.sample.steps = 50;
    o.sample.guidance = 2.5;
    o.window = static_cast<int> (state.range (0));
    state.counters["bf16"] = m->denoiser->useBfloat16Stylization (state.range (1) != 0);
    for (auto _ : state)
        benchmark::DoNotOptimize (generateLongForm (m->denoiser, m->diffusion, m->featurizer(), mel, {}, o));
    const auto plan = planWindows (0, 1800, o.window, o.overlapFrames());
    int frames = 0;
    for (const auto& w : plan)
        frames += w.end - w.start;
    state.counters["windows"] = static_cast<double> (plan.size());
    state.counters["frames_denoised"] = frames; // 1800 in one window; overlaps are denoised twice
    m->denoiser->useBfloat16Stylization (false);
}

/** The stylization GEMMs alone: per layer, silu(emb) (T, 512) x that layer's fused emb weights (512, 3 x 2 D), the
    largest matrix products of a conditional call, as the BLAS runs them (what the rest of the call is measured
   against). */
void stylizationGemm (benchmark::State& state)
{
    setThreadCount();
    const auto& c = paperModel()->config.denoiser;
    const int64_t T = state.range (0), width = 3 * 2 * c.latent;
    const auto type = state.range (1) != 0 && nativeBfloat16() ? torch::kBFloat16 : torch::kFloat32;
    auto act = torch::randn ({ T, c.timeEmbed() }), weight = torch::randn ({ c.timeEmbed(), width }).to (type),
         bias = torch::randn ({ width }).to (type);
    ScopedBlasThreading blasFirst;
    for (auto _ : state)
    {
        const auto a = act.to (type); // once per call, as the denoiser converts silu(emb)
        for (int layer = 0; layer < c.layers; ++layer)
            benchmark::DoNotOptimize (torch::addmm (bias, a, weight).to (torch::kFloat32));
    }
    state.counters["bf16"] = type == torch::kBFloat16;
    const double flops = 2.0 * double (T) * c.timeEmbed() * double (width) * c.layers;
    state.counters["GFLOP"] = flops / 1e9;
    state.counters["GFLOP/s"] =
        benchmark::Counter (flops, benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1000);
}

/** One call of the bundled default model (ICTUS_BENCH_MODEL: another) on its own window, as the sampler makes it:
    conditional (range 0 = 1) or with the unconditional condition, whose stylization is one row; their difference is
    what the per-frame stylization costs a call. */
void bundledCall (benchmark::State& state)
{
    setThreadCount();
    const char* path = std::getenv ("ICTUS_BENCH_MODEL");
    static auto model = loadDiffusionModel (path != nullptr ? path : ICTUS_BUNDLED_MODEL);
    model->eval();
    torch::NoGradGuard noGrad;
    const int T = model->config.maxWindow();
    auto cond = state.range (0) != 0 ? model->denoiser->encode (torch::randn ({ 1, T, model->config.conditionWidth() }))
                                     : model->denoiser->unconditional (1);
    auto x = torch::randn ({ 1, T, 26 });
    auto t = torch::tensor ({ int64_t (500) });
    state.counters["bf16"] = model->denoiser->useBfloat16Stylization (true);
    state.counters["frames"] = T;
    state.counters["layers"] = model->config.denoiser.layers;
    ScopedBlasThreading blasFirst;
    model->denoiser->forward (x, t, cond);
    for (auto _ : state)
        benchmark::DoNotOptimize (model->denoiser->forward (x, t, cond));
}

void musicEncoder60s (benchmark::State& state)
{
    setThreadCount();
    auto& m = paperModel();
    auto mel = torch::rand ({ 1, 5400, 128 });
    for (auto _ : state)
        benchmark::DoNotOptimize (m->musicFeatures (mel));
}
} // namespace

BENCHMARK (denoiserCall)
    ->Args ({ 1800, 0, 0 })
    ->Args ({ 1800, 1, 0 })
    ->Args ({ 1800, 1, 1 })
    ->Args ({ 900, 0, 0 })
    ->Unit (benchmark::kMillisecond)
    ->MinTime (3.0)
    ->UseRealTime();
BENCHMARK (stylizationGemm)
    ->Args ({ 1800, 0 })
    ->Args ({ 1800, 1 })
    ->Unit (benchmark::kMillisecond)
    ->MinTime (2.0)
    ->UseRealTime();
BENCHMARK (bundledCall)->Arg (1)->Arg (0)->Unit (benchmark::kMillisecond)->MinTime (2.0)->UseRealTime();
BENCHMARK (unconditionalCall)->Unit (benchmark::kMillisecond)->MinTime (2.0)->UseRealTime();
BENCHMARK (musicEncoder60s)->Unit (benchmark::kMillisecond)->Iterations (3)->UseRealTime();
BENCHMARK (generate60s)
    ->Args ({ 900, 0 })
    ->Args ({ 1800, 0 })
    ->Args ({ 1800, 1 })
    ->Unit (benchmark::kSecond)
    ->Iterations (1)
    ->UseRealTime();
BENCHMARK_MAIN();
