#pragma once

// Gaussian diffusion as the reference uses it (spec §5, from guided-diffusion): linear betas, coefficients in
// float64 cast to float32 when indexed, x0 (START_X) or epsilon prediction, DDIM steps on respaced schedules.

#include <torch/torch.h>

#include <string>
#include <vector>

namespace ictus
{

/** What the network predicts. */
enum class Prediction
{
    x0,     ///< START_X, the reference's choice
    epsilon ///< the paper's ablation
};

/** How a schedule of N < T sampling steps is chosen. */
enum class Spacing
{
    evenly,  ///< t_i = round(i (T-1) / (N-1)), i = 0..N-1: both 0 and T-1 (N = 1 gives {T-1})
    trailing ///< t_i = round(T - i T / N) - 1: starts at T-1, ends at T/N - 1
};

/** The timesteps of an N-step schedule over T, in sampling order (descending). Throws for N outside 1..T. */
std::vector<int64_t> respacedTimesteps (int T, int steps, Spacing spacing);

/** Throws ictus::Error (`what` first) unless the timesteps are not empty and descend within 0..T-1. */
void checkTimesteps (const std::vector<int64_t>& timesteps, int T, const std::string& what);

/** The process: betas linspace(1e-4, 0.02, T) (scaled by 1000/T), cumulative products in float64. */
class GaussianDiffusion
{
public:
    explicit GaussianDiffusion (int steps = 1000, Prediction prediction = Prediction::x0);

    int steps() const { return static_cast<int> (betas.size()); }
    Prediction prediction() const { return mean; }

    /** alpha-bar of step t (float64). */
    double alphaBar (int64_t t) const { return alphasCumprod.at (static_cast<size_t> (t)); }

    /** x_t = sqrt(ab_t) x0 + sqrt(1 - ab_t) noise; t (B) int64, x0 (B, ...). */
    torch::Tensor qSample (const torch::Tensor& x0, const torch::Tensor& t, const torch::Tensor& noise) const;

    /** The x0 prediction from the network output (itself for x0, converted for epsilon). */
    torch::Tensor predictX0 (const torch::Tensor& output, const torch::Tensor& xt, const torch::Tensor& t) const;

    /** epsilon implied by x_t and an x0 prediction: (sqrt(1/ab) x_t - x0) / sqrt(1/ab - 1). */
    torch::Tensor epsilonFrom (const torch::Tensor& xt, const torch::Tensor& t, const torch::Tensor& x0) const;

    /**
        One DDIM step from x_t at step t to the previous kept step tPrev (-1: the end, ab = 1): returns x_tPrev.
        noise is used only when eta > 0 (may be undefined otherwise).
    */
    torch::Tensor ddimStep (const torch::Tensor& xt, const torch::Tensor& x0, int64_t t, int64_t tPrev, double eta,
                            const torch::Tensor& noise) const;

    /** A per-sample coefficient table (float64 values at t, cast to float32), shaped to broadcast over x. */
    torch::Tensor coefficient (const std::vector<double>& table, const torch::Tensor& t,
                               const torch::Tensor& like) const;

    std::vector<double> betas, alphasCumprod, alphasCumprodPrev;

private:
    Prediction mean;
    std::vector<double> sqrtAb, sqrtOneMinusAb, sqrtRecipAb, sqrtRecipM1Ab;
};

} // namespace ictus
