#pragma once

// The tiny diffusion model the API tests generate with: one layer of width 32, a 90-row table, 60 trained frames.

#include "diffusion/DiffusionModel.h"

#include <cmath>

namespace ictus::test
{

/** A tiny model from `c` (its sizes overwritten), denoiser weights random (seeded), so outputs are not trivially
    zero. */
inline DiffusionModel tinyDiffusionModel (DiffusionModelConfig c, uint64_t seed)
{
    c.denoiser.layers = 1;
    c.denoiser.latent = 32;
    c.denoiser.ffn = 32;
    c.denoiser.heads = 4;
    c.denoiser.numFrames = 90;
    c.trainedFrames = 60;
    torch::manual_seed (seed); // the music encoder's initial weights too
    DiffusionModel m (c);
    torch::NoGradGuard noGrad;
    for (auto& p : m->denoiser->parameters())
        p.copy_ (torch::randn_like (p) * 0.2);
    return m;
}

/** A smooth mel of `frames` frames that is not constant: 0.5 + 0.4 sin(step i) over its values. */
inline MelFrames sineMel (int frames, float step = 0.01f)
{
    MelFrames m;
    m.frames = frames;
    for (int i = 0; i < frames * 128; ++i)
        m.values.push_back (0.5f + 0.4f * std::sin (step * float (i)));
    return m;
}

} // namespace ictus::test
