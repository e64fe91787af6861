#pragma once

// DDIM sampling on respaced schedules with classifier-free guidance and prefix inpainting (the long-form and
// incremental machinery constrains each window's first frames to motion that already exists).

#include "diffusion/Denoiser.h"
#include "diffusion/GaussianDiffusion.h"

#include <functional>
#include <string>
#include <vector>

namespace ictus
{

/** The sampler's settings. */
struct SampleOptions
{
    int steps = 50; ///< 1..T
    Spacing spacing = Spacing::evenly;
    std::vector<int64_t> timesteps; ///< when not empty, these (descending in 0..T-1) instead of `steps` respaced:
                                    ///< a distilled model's own schedule
    double eta = 0.0;
    double guidance = 1.0;          ///< x0 = x0(uncond) + s (x0(cond) - x0(uncond)); 1 = conditional only
    double guidanceLow = 0.0;       ///< guidance only at steps whose t / T lies in [guidanceLow, guidanceHigh]
    double guidanceHigh = 1.0;      ///< (Kynkaanniemi et al. 2024's limited interval); elsewhere conditional only
    std::vector<int> alwaysGuided;  ///< keypoints (0..12) guided at every step, outside the interval too
    torch::Tensor framingSize;      ///< (B, 2) when defined: each step's x0 scaled to this torso width and height
                                    ///< (diffusion/Framing.h)
    std::vector<float> imageOffset; ///< the model's motion mean / motion scale, for framingSize (empty = 0)

    /** Throws ictus::Error when out of range for a T-step diffusion. */
    void validate (int T) const;

    /** The timesteps sampled, in order: `timesteps`, else `steps` respaced over T. */
    std::vector<int64_t> schedule (int T) const;
};

/** The guidance scale of each sample's step and coordinate, (B, 1, coordinates) for t / T given per sample (B):
    `guidance` where t / T lies in [low, high] and at the always-guided keypoints' x and y, 1 elsewhere. */
torch::Tensor guidanceScales (const torch::Tensor& where, double guidance, double low, double high,
                              const std::vector<int>& alwaysGuided, int64_t coordinates);

/** Throws ictus::Error naming `what` unless every keypoint lies in 0..12. */
void checkGuidedKeypoints (const std::vector<int>& keypoints, const std::string& what);

/** Called before each step with (step index, number of steps); returning false cancels the sampling. */
using StepCallback = std::function<bool (int, int)>;

/**
    DDIM from x_T (B, T, 26) under the condition. When `known` (B, K, 26) is given, the first K frames are
    inpainted: at every step they are replaced by q_sample(known, t) before the network sees them, and the
    result's first K frames equal `known` exactly; a context model is also given the first min(K, contextFrames)
    of them clean; with a framingSize, each step's x0 prediction is first scaled to that torso width and height (one
   camera across windows). `uncond` is the condition for guidance (needed when guidance != 1). Returns the sample, or an
    undefined tensor when the callback cancelled.
*/
torch::Tensor ddimSample (Denoiser& denoiser, const GaussianDiffusion& diffusion, const MusicCondition& cond,
                          const MusicCondition* uncond, const torch::Tensor& xT, const SampleOptions& options,
                          torch::Generator& gen, const torch::Tensor& known = {}, const StepCallback& onStep = {});

/** A CPU generator seeded deterministically. */
torch::Generator seededGenerator (uint64_t seed);

} // namespace ictus
