#pragma once

// Progressive distillation (Salimans and Ho 2022) of a guided DDIM sampler: a student learns to take in one step
// what its teacher takes in two, with the teacher's classifier-free guidance folded in (the student runs
// unguided, one call per step); each round halves the steps, the student of one round teaching the next. Training
// only (ictus_diffusion_training): `ictus distill` runs the rounds.

#include "diffusion/DiffusionModel.h"
#include "diffusion/SampleDraws.h"

#include <vector>

namespace ictus
{

/** A teacher's schedule for a student's: each of the student's steps t -> next taken in two, through the midpoint
    (t + next) / 2 rounded down, where there is a whole step between them (the end of sampling counts as -1); a step
    with none between is taken once. Descending, the student's timesteps among them. */
std::vector<int64_t> teacherTimesteps (const std::vector<int64_t>& student);

/** The schedules of `rounds` rounds that end at `last`: schedules[r] is round r's teacher, schedules[r + 1] its
    student (schedules[rounds] == last); each the teacherTimesteps of the next. */
std::vector<std::vector<int64_t>> distillationSchedules (const std::vector<int64_t>& last, int rounds);

/** The x0 whose deterministic DDIM step from x_t at t lands on `target` at `next` (-1: the end, where it is the
    target itself): what the student must predict to take the teacher's two steps in one. Per sample t (B). */
torch::Tensor x0Reaching (const GaussianDiffusion& diffusion, const torch::Tensor& xt, const torch::Tensor& t,
                          const torch::Tensor& next, const torch::Tensor& target);

/** One deterministic DDIM step per sample (eta 0) from x_t at t (B) to next (B; -1: the end) given an x0 prediction. */
torch::Tensor ddimStepPerSample (const GaussianDiffusion& diffusion, const torch::Tensor& xt, const torch::Tensor& t,
                                 const torch::Tensor& next, const torch::Tensor& x0);

/** A copy of a per-frame-stylization model in the split stylization (DenoiserConfig::splitStylization), to distil it
    into: every tensor as the original's, and each block's music Linear a copy of its emb Linear with a zero bias, so
    that the copy starts from emb(silu(time)) + emb(silu(music)) where the original has emb(silu(time + music)). */
DiffusionModel splitStylizationCopy (const DiffusionModel& perFrame);

/** The teacher of a round: a denoiser, its guidance (1 = one call a step) and the schedule it takes. */
struct DistillationTeacher
{
    Denoiser* denoiser = nullptr;
    double guidance = 1.0;
    std::vector<int64_t> timesteps; ///< its schedule: the student's with the midpoints (teacherTimesteps)
    double guidanceLow = 0.0;       ///< guided only at steps whose t / T lies in [guidanceLow, guidanceHigh], as
    double guidanceHigh = 1.0;      ///< SampleOptions' interval; elsewhere conditional only
    std::vector<int> alwaysGuided;  ///< keypoints guided at every step, outside the interval too (SampleOptions)
};

/** The loss of one distillation step and what it is made of. */
struct DistillationTerms
{
    torch::Tensor total; ///< the weighted mean squared error of the student's x0 against the target
    torch::Tensor mse;   ///< unweighted
    double meanStep = 0; ///< the mean index of the student's steps drawn (0 = the first, noisiest)
};

/**
    One step of progressive distillation on normalized motion x0 (B, T, 26) with its condition (B, T, F): for each
    sample a step of the student's schedule (t -> next) drawn uniformly, x_t = q(x0, t), the teacher's two guided
    DDIM steps from x_t without gradient, and the student's x0 at (x_t, t) regressed onto the x0 that reaches the
    teacher's result in one step, weighted by max(SNR(t), 1) (the paper's truncated SNR weighting).
*/
DistillationTerms distillationStep (Denoiser& student, const GaussianDiffusion& diffusion, const torch::Tensor& x0,
                                    const torch::Tensor& features, const std::vector<int64_t>& studentTimesteps,
                                    const DistillationTeacher& teacher, SampleDraws& draws);

} // namespace ictus
