#include "models/Contrastive.h"

#include "ictus/Error.h"
#include "ictus/Types.h"
#include "models/ConfigJson.h"

namespace ictus
{

namespace
{
double uniform (std::mt19937_64& rng, double high)
{
    return high <= 0.0 ? 0.0 : std::uniform_real_distribution<double> (0.0, high) (rng);
}

void cut (const torch::Tensor& mel, const torch::Tensor& motion, double start, double clip, torch::Tensor& melClip,
          torch::Tensor& motionClip)
{
    const auto motionStart = int64_t (layout::motionFps * start);
    const auto motionFrames = int64_t (std::llround (layout::motionFps * clip));
    const auto melStart = motionStart * layout::melPerMotion;
    check (motionStart + motionFrames <= motion.size (1) && melStart + motionFrames * 3 <= mel.size (1),
           "buildPairs: the clip runs past the end of the sample");
    motionClip = motion.slice (1, motionStart, motionStart + motionFrames);
    melClip = mel.slice (1, melStart, melStart + motionFrames * layout::melPerMotion);
}

torch::Tensor timeMean (const torch::Tensor& p)
{
    return p.mean (1); // (B, T, 1) -> (B, 1)
}
} // namespace

nlohmann::json ContrastiveRecipe::toJson() const
{
    return { { "batch_size", batchSize },
             { "learning_rate", learningRate },
             { "epochs", epochs },
             { "sample_seconds", sampleSeconds },
             { "clip_seconds", clipSeconds },
             { "shuffle", shuffle },
             { "evaluate_every", evaluateEvery },
             { "seed", seed },
             { "optimizer", "adam" },
             { "pairs", "easy in epoch 0, then hard" } };
}

ContrastiveRecipe ContrastiveRecipe::fromJson (const nlohmann::json& json)
{
    ContrastiveRecipe r;
    try
    {
        r.batchSize = configInt (json, "batch_size", r.batchSize, "contrastive recipe");
        r.learningRate = json.value ("learning_rate", r.learningRate);
        r.epochs = configInt (json, "epochs", r.epochs, "contrastive recipe");
        r.sampleSeconds = json.value ("sample_seconds", r.sampleSeconds);
        r.clipSeconds = json.value ("clip_seconds", r.clipSeconds);
        r.shuffle = json.value ("shuffle", r.shuffle);
        r.evaluateEvery = configInt (json, "evaluate_every", r.evaluateEvery, "contrastive recipe");
        r.seed = configWhole<uint64_t> (json, "seed", r.seed, "contrastive recipe");
    }
    catch (const nlohmann::json::exception& e)
    {
        throw Error (std::string ("contrastive recipe: ") + e.what());
    }
    r.validate();
    return r;
}

void ContrastiveRecipe::validate() const
{
    check (batchSize > 0 && epochs >= 0 && learningRate > 0.0 && evaluateEvery > 0,
           "contrastive recipe: sizes and rates must be positive");
    check (clipSeconds > 0.0 && clipSeconds * 3.0 <= sampleSeconds + 1e-9,
           "contrastive recipe: clip_seconds must be > 0 and <= sample_seconds / 3 (got " + std::to_string (clipSeconds)
               + " and " + std::to_string (sampleSeconds) + ")");
}

PairMode pairModeForEpoch (int epoch)
{
    return epoch == 0 ? PairMode::easy : PairMode::hard;
}

std::string pairModeName (PairMode mode)
{
    return mode == PairMode::easy ? "easy" : mode == PairMode::hard ? "hard" : "super_hard";
}

ContrastivePairs buildPairs (const torch::Tensor& mel, const torch::Tensor& motion, PairMode mode, double clipSeconds,
                             std::mt19937_64& rng)
{
    check (mel.dim() == 3 && motion.dim() == 4 && mel.size (0) == motion.size (0)
               && mel.size (1) == 3 * motion.size (1),
           "buildPairs: expected mel (B, 90S, 128) and motion (B, 30S, 13, 2)");
    const double sample = double (motion.size (1)) / layout::motionFps, c = clipSeconds;
    check (c > 0.0 && c <= sample, "buildPairs: the clip is longer than the sample");
    ContrastivePairs p;
    if (mode == PairMode::easy)
        p.start1 = p.start2 = uniform (rng, sample - c);
    else if (mode == PairMode::hard)
    {
        check (2.0 * c <= sample + 1e-9, "buildPairs: hard pairs need samples of at least two clips");
        p.start1 = uniform (rng, sample - 2.0 * c);
        p.start2 = p.start1 + c + uniform (rng, sample - 2.0 * c - p.start1);
    }
    else
    {
        p.start1 = uniform (rng, std::max (0.0, sample - c - 5.0));
        p.start2 = std::min (p.start1 + uniform (rng, 4.5), sample - c);
    }
    cut (mel, motion, p.start1, c, p.mel1, p.motion1);
    cut (mel, motion, p.start2, c, p.mel2, p.motion2);
    if (mode == PairMode::easy)
    {
        p.mel2 = p.mel1.flip (0);
        p.motion2 = p.motion1.flip (0);
    }
    return p;
}

double syncAccuracy (const torch::Tensor& p11, const torch::Tensor& p12)
{
    const auto hits = (p11 > 0.5).sum() + (p12 < 0.5).sum();
    return hits.item<double>() / double (p11.numel() + p12.numel());
}

ContrastiveOutcome contrastiveObjective (M2SNet& net, const ContrastivePairs& pairs)
{
    const auto p11 = net->forward (pairs.mel1, pairs.motion1), p12 = net->forward (pairs.mel1, pairs.motion2);
    const auto p22 = net->forward (pairs.mel2, pairs.motion2), p21 = net->forward (pairs.mel2, pairs.motion1);
    namespace F = torch::nn::functional;
    auto bce = [] (const torch::Tensor& p, float target)
    { return F::binary_cross_entropy (timeMean (p), torch::full_like (timeMean (p), target)); };
    ContrastiveOutcome out;
    out.loss = bce (p11, 1.0f) + bce (p12, 0.0f) + bce (p22, 1.0f) + bce (p21, 0.0f);
    out.accuracy = syncAccuracy (p11.detach(), p12.detach());
    out.syncMean = p11.detach().mean().item<double>();
    out.nonSyncMean = p12.detach().mean().item<double>();
    return out;
}

std::unique_ptr<torch::optim::Adam> makeContrastiveOptimizer (M2SNet& net, const ContrastiveRecipe& recipe)
{
    recipe.validate();
    return std::make_unique<torch::optim::Adam> (net->parameters(), torch::optim::AdamOptions (recipe.learningRate));
}

ContrastiveOutcome contrastiveTrainStep (M2SNet& net, torch::optim::Optimizer& optimizer, const ContrastivePairs& pairs)
{
    net->train();
    optimizer.zero_grad();
    auto out = contrastiveObjective (net, pairs);
    out.loss.backward();
    optimizer.step();
    out.loss = out.loss.detach();
    return out;
}

ContrastiveOutcome contrastiveEvaluate (M2SNet& net, const ContrastivePairs& pairs)
{
    torch::NoGradGuard noGrad;
    net->eval();
    return contrastiveObjective (net, pairs);
}

} // namespace ictus
