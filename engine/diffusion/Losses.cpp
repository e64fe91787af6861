#include "diffusion/Losses.h"

#include "data/Skeleton.h"
#include "ictus/Error.h"

#include <algorithm>

namespace ictus
{

torch::Tensor headDims()
{
    return torch::arange (0, 10, torch::kInt64);
}

torch::Tensor elbowDims()
{
    return torch::arange (14, 22, torch::kInt64);
}

torch::Tensor limbLengths (const torch::Tensor& motion)
{
    std::vector<int64_t> parents, children;
    for (const auto& [parent, child] : skeleton::drawnLimbs)
        parents.push_back (parent), children.push_back (child);
    const auto joints = motion.reshape ({ motion.size (0), motion.size (1), 13, 2 });
    const auto d = joints.index_select (2, torch::tensor (children).to (motion.device()))
                   - joints.index_select (2, torch::tensor (parents).to (motion.device()));
    return (d.pow (2).sum (-1) + 1e-8).sqrt(); // the epsilon keeps the gradient finite at a limb of length 0
}

namespace
{
torch::Tensor frameDiff (const torch::Tensor& x)
{
    const auto T = x.size (1);
    return x.narrow (1, 1, T - 1) - x.narrow (1, 0, T - 1);
}

/** Σ mask · mean over features of (a - b)^2, divided by Σ mask (all frames when mask is undefined). */
torch::Tensor maskedMse (const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& mask)
{
    auto perFrame = (a - b).pow (2).mean (-1);
    if (! mask.defined())
        return perFrame.mean();
    auto m = mask.to (perFrame.dtype());
    return (perFrame * m).sum() / m.sum();
}

/** Mean squared difference of the limbs' lengths, over the samples of rows (all when undefined). */
torch::Tensor boneTerm (const torch::Tensor& pred, const torch::Tensor& x0, const torch::Tensor& rows)
{
    const auto perSample = (limbLengths (pred) - limbLengths (x0)).pow (2).mean ({ 1, 2 });
    if (! rows.defined())
        return perSample.mean();
    const auto r = rows.to (perSample.dtype());
    return (perSample * r).sum() / r.sum().clamp_min (1.0);
}
} // namespace

LossTerms diffusionLosses (const torch::Tensor& pred, const torch::Tensor& x0, const torch::Tensor& mask,
                           const LossWeights& w, const MotionFeatureFn& features, const MotionFeatureFn& limbSpace,
                           const torch::Tensor& boneRows)
{
    check (pred.sizes() == x0.sizes() && pred.dim() == 3 && pred.size (2) == 26 && pred.size (1) >= 2,
           "losses: prediction and target must both be (B, T >= 2, 26), got " + c10::str (pred.sizes()) + " and "
               + c10::str (x0.sizes()));
    LossTerms l;
    l.mse = (x0 - pred).pow (2).mean();
    l.reconstruction = maskedMse (pred, x0, mask);
    auto dp = frameDiff (pred);
    l.velocity = (frameDiff (x0) - dp).pow (2).mean();
    l.elbow = dp.index_select (2, elbowDims()).pow (2).mean();
    l.head = dp.index_select (2, headDims()).pow (2).mean();
    const auto inLimbSpace = [&] (const torch::Tensor& x) { return limbSpace ? limbSpace (x) : x; };
    l.bone = w.bone != 0.0
                 ? boneTerm (inLimbSpace (pred), inLimbSpace (x0), boneRows)
                 : torch::zeros ({}, pred.options()); // lengths of the coordinates, not of the normalized offsets
    l.feature = features ? (features (pred) - features (x0)).abs().mean() : torch::zeros ({}, pred.options());
    const double elbowSign = w.elbowSign == ElbowSign::code ? -1.0 : 1.0;
    l.total = w.reconstruction * l.reconstruction + w.feature * l.feature + w.velocity * l.velocity
              + elbowSign * w.elbow * l.elbow.clamp (-w.elbowClamp, w.elbowClamp) + w.head * l.head + w.bone * l.bone;
    return l;
}

torch::Tensor dropCondition (const torch::Tensor& features, const TrainingSwitches& s, SampleDraws& draws)
{
    if (s.conditionDropout <= 0.0)
        return features;
    const auto T = features.size (1);
    auto perRow = s.faithfulFrameDropout ? std::vector<int64_t> { T, 1 } : std::vector<int64_t> { 1, 1 };
    auto drop = draws.rand (perRow).to (features.options()) < s.conditionDropout;
    return features * (1.0 - drop.to (features.dtype()));
}

torch::Tensor dropCondition (const torch::Tensor& features, const TrainingSwitches& s, torch::Generator& gen)
{
    SampleDraws draws (gen, features.size (0));
    return dropCondition (features, s, draws);
}

torch::Tensor drawGivenFrames (int64_t frames, int contextFrames, double dropout, SampleDraws& draws)
{
    const auto most = std::min<int64_t> (contextFrames, frames - 1);
    if (most < 1)
        return torch::zeros ({ draws.rows(), frames });
    auto counts = draws.randint (1, most + 1, { 1 });
    counts = counts * (draws.rand ({ 1 }) >= dropout).to (torch::kInt64);
    return (torch::arange (frames, torch::kInt64).unsqueeze (0) < counts).to (torch::kFloat32);
}

torch::Tensor drawGivenFrames (int64_t batch, int64_t frames, int contextFrames, double dropout, torch::Generator& gen)
{
    SampleDraws draws (gen, batch);
    return drawGivenFrames (frames, contextFrames, dropout, draws);
}

LossTerms trainingStep (Denoiser& denoiser, const GaussianDiffusion& diffusion, const torch::Tensor& x0,
                        const torch::Tensor& musicFeatures, const TrainingStepOptions& o, torch::Generator& gen)
{
    if (o.sampleKeys.empty())
    {
        SampleDraws draws (gen, x0.size (0));
        return trainingStep (denoiser, diffusion, x0, musicFeatures, o, draws);
    }
    check (int64_t (o.sampleKeys.size()) == x0.size (0), "training step: " + std::to_string (o.sampleKeys.size())
                                                             + " sample keys for a batch of "
                                                             + std::to_string (x0.size (0)));
    SampleDraws draws (o.sampleKeys);
    return trainingStep (denoiser, diffusion, x0, musicFeatures, o, draws);
}

LossTerms trainingStep (Denoiser& denoiser, const GaussianDiffusion& diffusion, const torch::Tensor& x0,
                        const torch::Tensor& musicFeatures, const TrainingStepOptions& o, SampleDraws& draws)
{
    check (x0.dim() == 3 && musicFeatures.dim() == 3 && x0.size (1) == musicFeatures.size (1)
               && x0.size (0) == musicFeatures.size (0),
           "training step: motion " + c10::str (x0.sizes()) + " and music features " + c10::str (musicFeatures.sizes())
               + " must be (B, T, 26) and (B, T, 64)");
    const auto B = x0.size (0), T = x0.size (1);
    auto t = draws.randint (0, diffusion.steps());
    auto noise = draws.randn ({ T, x0.size (2) }).to (x0.options());
    auto xt = diffusion.qSample (x0, t, noise);
    torch::Tensor mask;
    if (o.switches.faithfulMask60)
        mask = (torch::arange (T, torch::kInt64) < std::min<int64_t> (T, 60))
                   .to (x0.dtype())
                   .unsqueeze (0)
                   .expand ({ B, T });
    auto cond = denoiser->encode (dropCondition (musicFeatures, o.switches, draws));
    torch::Tensor given, lossMask = mask;
    if (denoiser->config.contextFrames > 0)
    {
        check (! o.switches.faithfulMask60, "training step: a context model cannot train under B1's 60-frame mask");
        auto frames = drawGivenFrames (T, denoiser->config.contextFrames, o.contextDropout, draws).to (x0.device());
        given = givenInput (x0, frames);
        lossMask = 1.0 - frames.to (x0.dtype());
    }
    auto out = denoiser->forward (xt, t, cond, mask, given);
    auto pred = diffusion.predictX0 (out, xt, t);
    const auto boneRows =
        o.weights.boneBelow < 1.0 ? (t < int64_t (o.weights.boneBelow * double (diffusion.steps()))) : torch::Tensor();
    auto terms = diffusionLosses (pred, x0, lossMask, o.weights, o.motionFeatures, o.limbSpace, boneRows);
    if (diffusion.prediction() == Prediction::epsilon)
    {
        // the epsilon ablation regresses the noise; the other terms act on the implied x0
        auto eps = maskedMse (out, noise, lossMask);
        terms.total = terms.total + o.weights.reconstruction * (eps - terms.reconstruction);
        terms.reconstruction = eps;
    }
    return terms;
}

} // namespace ictus
