#include "diffusion/GaussianDiffusion.h"

#include "ictus/Error.h"

#include <cmath>

namespace ictus
{

std::vector<int64_t> respacedTimesteps (int T, int steps, Spacing spacing)
{
    check (steps >= 1 && steps <= T,
           "diffusion: steps must be in 1.." + std::to_string (T) + ", got " + std::to_string (steps));
    std::vector<int64_t> ts;
    for (int i = 0; i < steps; ++i)
    {
        if (spacing == Spacing::trailing)
            ts.push_back (std::llround (T - i * double (T) / steps) - 1);
        else
            ts.push_back (steps == 1 ? T - 1 : std::llround ((steps - 1 - i) * double (T - 1) / (steps - 1)));
    }
    return ts;
}

void checkTimesteps (const std::vector<int64_t>& ts, int T, const std::string& what)
{
    check (! ts.empty(), what + ": no timesteps");
    for (std::size_t i = 0; i < ts.size(); ++i)
        check (ts[i] >= 0 && ts[i] < T && (i == 0 || ts[i] < ts[i - 1]),
               what + ": the timesteps must descend within 0.." + std::to_string (T - 1));
}

GaussianDiffusion::GaussianDiffusion (int T, Prediction prediction) : mean (prediction)
{
    check (T >= 1, "diffusion: at least one step");
    const double scale = 1000.0 / T, lo = scale * 1e-4, hi = scale * 0.02;
    double ab = 1.0;
    for (int i = 0; i < T; ++i)
    {
        // as numpy.linspace: i * step + lo, the last one exactly hi
        const double step = T == 1 ? 0.0 : (hi - lo) / double (T - 1);
        const double beta = (i == T - 1 && T > 1) ? hi : i * step + lo;
        alphasCumprodPrev.push_back (ab);
        ab *= 1.0 - beta;
        betas.push_back (beta);
        alphasCumprod.push_back (ab);
        sqrtAb.push_back (std::sqrt (ab));
        sqrtOneMinusAb.push_back (std::sqrt (1.0 - ab));
        sqrtRecipAb.push_back (std::sqrt (1.0 / ab));
        sqrtRecipM1Ab.push_back (std::sqrt (1.0 / ab - 1.0));
    }
}

torch::Tensor GaussianDiffusion::coefficient (const std::vector<double>& table, const torch::Tensor& t,
                                              const torch::Tensor& like) const
{
    auto all = torch::tensor (table, torch::kFloat64);
    auto c = all.index_select (0, t.to (torch::kInt64).cpu()).to (like.scalar_type()).to (like.device());
    std::vector<int64_t> shape (static_cast<size_t> (like.dim()), 1);
    shape[0] = c.size (0);
    return c.view (shape);
}

torch::Tensor GaussianDiffusion::qSample (const torch::Tensor& x0, const torch::Tensor& t,
                                          const torch::Tensor& noise) const
{
    return coefficient (sqrtAb, t, x0) * x0 + coefficient (sqrtOneMinusAb, t, x0) * noise;
}

torch::Tensor GaussianDiffusion::epsilonFrom (const torch::Tensor& xt, const torch::Tensor& t,
                                              const torch::Tensor& x0) const
{
    return (coefficient (sqrtRecipAb, t, xt) * xt - x0) / coefficient (sqrtRecipM1Ab, t, xt);
}

torch::Tensor GaussianDiffusion::predictX0 (const torch::Tensor& output, const torch::Tensor& xt,
                                            const torch::Tensor& t) const
{
    if (mean == Prediction::x0)
        return output;
    return coefficient (sqrtRecipAb, t, xt) * xt - coefficient (sqrtRecipM1Ab, t, xt) * output;
}

torch::Tensor GaussianDiffusion::ddimStep (const torch::Tensor& xt, const torch::Tensor& x0, int64_t t, int64_t tPrev,
                                           double eta, const torch::Tensor& noise) const
{
    auto tt = torch::full ({ xt.size (0) }, t, torch::kInt64);
    auto eps = epsilonFrom (xt, tt, x0);
    const double ab = alphaBar (t), abPrev = tPrev < 0 ? 1.0 : alphaBar (tPrev);
    // as the reference: alpha-bars cast to float32 first, the rest in float32
    const float abF = float (ab), abPrevF = float (abPrev);
    const float sigma = float (eta) * std::sqrt ((1.0f - abPrevF) / (1.0f - abF)) * std::sqrt (1.0f - abF / abPrevF);
    auto out = x0 * std::sqrt (abPrevF) + eps * std::sqrt (std::max (0.0f, 1.0f - abPrevF - sigma * sigma));
    if (sigma > 0.0f)
        out = out + noise * sigma;
    return out;
}

} // namespace ictus
