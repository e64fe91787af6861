#pragma once

// Small models and inputs shared by the diffusion tests (fixed seeds, sizes that run in CI time on 2 cores).

#include "diffusion/Denoiser.h"
#include "diffusion/LongForm.h"

#include <torch/torch.h>

namespace ictus::test
{

/** A small denoiser: `layers` layers of width `latent`, 4 heads, a position table of `frames`. */
inline DenoiserConfig smallDenoiser (int frames, int layers = 2, int latent = 32)
{
    DenoiserConfig c;
    c.layers = layers;
    c.latent = latent;
    c.ffn = latent;
    c.heads = 4;
    c.numFrames = frames;
    return c;
}

/** Gives every parameter (the zero-initialised ones too) random values, so no output is trivially zero. */
inline void randomizeParameters (torch::nn::Module& m, uint64_t seed, double scale = 0.2)
{
    torch::manual_seed (seed);
    torch::NoGradGuard noGrad;
    for (auto& p : m.parameters())
        p.copy_ (torch::randn_like (p) * scale);
}

/** A cheap stand-in for the music encoder: mean of each 3 mel frames, first 64 bins (same frame alignment). */
inline MusicFeaturizer cheapFeaturizer()
{
    return [] (const torch::Tensor& mel)
    {
        auto pooled = torch::avg_pool1d (mel.transpose (1, 2), { 3 }, { 3 }, { 0 }, true, false).transpose (1, 2);
        return pooled.narrow (2, 0, 64).contiguous();
    };
}

/** A smooth synthetic mel (frames, 128) in [0, 1]: drifting sinusoids over time and bins. */
inline torch::Tensor syntheticMel (int64_t frames, double phase = 0.0)
{
    auto t = torch::arange (frames, torch::kFloat32).unsqueeze (1) / 90.0;
    auto bins = torch::arange (128, torch::kFloat32).unsqueeze (0) / 128.0;
    return 0.5 + 0.4 * torch::sin (6.28 * (t * 1.7 + bins * 3.0) + phase) * torch::cos (6.28 * t * 0.13);
}

/** Smooth synthetic conductor-like motion (B, T, 26): a base pose plus per-joint sinusoids, random phases. */
inline torch::Tensor syntheticMotion (int64_t batch, int64_t frames, torch::Generator& gen)
{
    auto base = torch::linspace (0.2, 0.8, 26).view ({ 1, 1, 26 });
    auto phase = torch::rand ({ batch, 1, 26 }, gen) * 6.28;
    auto t = torch::arange (frames, torch::kFloat32).view ({ 1, frames, 1 }) / 30.0;
    return base + 0.05 * torch::sin (6.28 * 0.5 * t + phase);
}

} // namespace ictus::test
