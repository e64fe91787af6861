#include "diffusion/Sampler.h"

#include "diffusion/Framing.h"

#include "ictus/Error.h"
#include "ictus/Types.h"
#include "core/Format.h"
#include "core/Threads.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

namespace ictus
{

void SampleOptions::validate (int T) const
{
    check (steps >= 1 && steps <= T,
           "sampler: steps must be in 1.." + std::to_string (T) + ", got " + std::to_string (steps));
    if (! timesteps.empty())
        checkTimesteps (timesteps, T, "sampler");
    check (std::isfinite (eta) && eta >= 0.0 && eta <= 1.0,
           "sampler: eta must be in [0, 1], got " + formatNumber (eta, 6));
    check (std::isfinite (guidance) && guidance >= 0.0 && guidance <= 20.0,
           "sampler: guidance must be in [0, 20], got " + formatNumber (guidance, 6));
    check (guidanceLow >= 0.0 && guidanceLow <= guidanceHigh && guidanceHigh <= 1.0,
           "sampler: the guidance interval must lie in [0, 1] with low <= high, got [" + formatNumber (guidanceLow, 6)
               + ", " + formatNumber (guidanceHigh, 6) + "]");
    checkGuidedKeypoints (alwaysGuided, "sampler");
}

void checkGuidedKeypoints (const std::vector<int>& keypoints, const std::string& what)
{
    for (int k : keypoints)
        check (k >= 0 && k < layout::joints, what + ": an always-guided keypoint must be in 0.."
                                                 + std::to_string (layout::joints - 1) + ", got " + std::to_string (k));
}

torch::Tensor guidanceScales (const torch::Tensor& where, double guidance, double low, double high,
                              const std::vector<int>& alwaysGuided, int64_t coordinates)
{
    checkGuidedKeypoints (alwaysGuided, "guidance");
    auto always = torch::zeros ({ coordinates }, torch::TensorOptions (torch::kBool).device (where.device()));
    for (int k : alwaysGuided)
    {
        check (coordinates >= layout::coords * (k + 1), "guidance: keypoint " + std::to_string (k) + " lies outside "
                                                            + std::to_string (coordinates) + " coordinates");
        always.narrow (0, layout::coords * k, layout::coords).fill_ (true);
    }
    const auto w = where.to (torch::kFloat64).view ({ -1, 1, 1 });
    const auto guided = (w >= low).logical_and (w <= high).logical_or (always.view ({ 1, 1, -1 }));
    return torch::where (guided, guidance, 1.0).to (torch::kFloat32);
}

std::vector<int64_t> SampleOptions::schedule (int T) const
{
    return timesteps.empty() ? respacedTimesteps (T, steps, spacing) : timesteps;
}

torch::Generator seededGenerator (uint64_t seed)
{
    return at::make_generator<at::CPUGeneratorImpl> (seed);
}

namespace
{
/** Replaces the first K frames of x by the known frames noised to step t (fresh noise), or exactly when t < 0. */
torch::Tensor constrain (const torch::Tensor& x, const torch::Tensor& known, const GaussianDiffusion& d, int64_t t,
                         torch::Generator& gen)
{
    if (! known.defined() || known.size (1) == 0)
        return x;
    auto fixed = known;
    if (t >= 0)
    {
        auto noise = torch::randn (known.sizes(), gen, known.options());
        fixed = d.qSample (known, torch::full ({ known.size (0) }, t, torch::kInt64), noise);
    }
    const auto K = known.size (1);
    return torch::cat ({ fixed, x.narrow (1, K, x.size (1) - K) }, 1);
}

/** The first `most` frames of `known` (all of them when fewer, or undefined). */
torch::Tensor leading (const torch::Tensor& known, int most)
{
    return known.defined() && known.size (1) > most ? known.narrow (1, 0, most) : known;
}

/** x0 at (x, t): conditional where `scale` is undefined, else x0(uncond) + scale (x0(cond) - x0(uncond)). */
torch::Tensor predict (Denoiser& den, const GaussianDiffusion& d, const torch::Tensor& x, int64_t t,
                       const MusicCondition& cond, const MusicCondition* uncond, const torch::Tensor& scale,
                       const torch::Tensor& given)
{
    auto tt = torch::full ({ x.size (0) }, t, torch::kInt64);
    auto x0 = d.predictX0 (den->forward (x, tt, cond, {}, given), x, tt);
    if (! scale.defined())
        return x0;
    auto x0u = d.predictX0 (den->forward (x, tt, *uncond, {}, given), x, tt);
    return x0u + (x0 - x0u) * scale;
}

/** The scale of a guided step outside the interval: per coordinate where keypoints are always guided (undefined:
    conditional only). Made once per sampling. */
torch::Tensor outsideScale (const SampleOptions& o, int64_t coordinates)
{
    if (o.guidance == 1.0 || o.alwaysGuided.empty())
        return {};
    return guidanceScales (torch::full ({ 1 }, -1.0, torch::kFloat64), o.guidance, 0.0, 1.0, o.alwaysGuided,
                           coordinates); // t / T = -1 lies in no interval: only the keypoints are guided
}
} // namespace

torch::Tensor ddimSample (Denoiser& den, const GaussianDiffusion& d, const MusicCondition& cond,
                          const MusicCondition* uncond, const torch::Tensor& xT, const SampleOptions& o,
                          torch::Generator& gen, const torch::Tensor& known, const StepCallback& onStep)
{
    o.validate (d.steps());
    check (o.guidance == 1.0 || uncond != nullptr, "sampler: guidance needs the unconditional condition");
    check (! known.defined() || (known.size (1) <= xT.size (1) && known.size (0) == xT.size (0)),
           "sampler: the known prefix " + (known.defined() ? c10::str (known.sizes()) : std::string())
               + " does not fit x_T " + c10::str (xT.sizes()));
    torch::NoGradGuard noGrad;
    ScopedBlasThreading blasFirst;
    const auto ts = o.schedule (d.steps());
    auto x = xT;
    // a context model also sees the known frames clean, the music-free guidance branch too, but no more than it was
    // trained to be given (the rest of a longer known part is only inpainted)
    const auto given =
        den->context_embed ? givenPrefix (leading (known, den->config.contextFrames), xT) : torch::Tensor();
    const auto inside = o.guidance == 1.0 ? torch::Tensor() : torch::scalar_tensor (o.guidance, torch::kFloat32);
    const auto outside = outsideScale (o, xT.size (2));
    for (size_t i = 0; i < ts.size(); ++i)
    {
        if (onStep && ! onStep (static_cast<int> (i), static_cast<int> (ts.size())))
            return {};
        x = constrain (x, known, d, ts[i], gen);
        const double where = double (ts[i]) / double (d.steps());
        const bool guided = where >= o.guidanceLow && where <= o.guidanceHigh;
        auto x0 = predict (den, d, x, ts[i], cond, uncond, guided ? inside : outside, given);
        if (o.framingSize.defined())
            x0 = holdFraming (x0, o.framingSize, o.imageOffset);
        const int64_t tPrev = i + 1 < ts.size() ? ts[i + 1] : -1;
        auto noise = o.eta > 0.0 ? torch::randn (x.sizes(), gen, x.options()) : torch::Tensor();
        x = d.ddimStep (x, x0, ts[i], tPrev, o.eta, noise);
    }
    return constrain (x, known, d, -1, gen);
}

} // namespace ictus
