#include "models/Contrastive.h"

#include "ictus/Error.h"

#include <gtest/gtest.h>

using namespace ictus;

namespace
{
/** Samples whose motion is a function of the music: sample i has a loudness level a_i (mel) and its wrists sit at
    a height that follows a_i, so a matched pair is recognisable and a batch-reversed one is not. */
void syntheticBatch (int64_t batch, int64_t seconds, torch::Tensor& mel, torch::Tensor& motion)
{
    const auto level = torch::linspace (0.1, 0.9, batch).view ({ batch, 1, 1 });
    mel = (level + 0.05 * torch::randn ({ batch, 90 * seconds, 128 })).clamp (0, 1);
    motion = torch::full ({ batch, 30 * seconds, 13, 2 }, 0.5f) + 0.01 * torch::randn ({ batch, 30 * seconds, 13, 2 });
    motion.select (2, 9).select (2, 1) += level.view ({ batch, 1 }) * 0.3;
    motion.select (2, 10).select (2, 1) -= level.view ({ batch, 1 }) * 0.3;
}
} // namespace

TEST (Contrastive, PaperRecipeDefaultsAndJsonRoundTrip)
{
    const ContrastiveRecipe paper;
    EXPECT_EQ (paper.batchSize, 10);
    EXPECT_DOUBLE_EQ (paper.learningRate, 1e-3);
    EXPECT_EQ (paper.epochs, 400);
    EXPECT_DOUBLE_EQ (paper.sampleSeconds, 30.0);
    EXPECT_DOUBLE_EQ (paper.clipSeconds, 10.0);
    EXPECT_FALSE (paper.shuffle);
    auto json = paper.toJson();
    json["epochs"] = 7;
    EXPECT_EQ (ContrastiveRecipe::fromJson (json).epochs, 7);
    json["clip_seconds"] = 11.0;
    EXPECT_THROW (ContrastiveRecipe::fromJson (json), Error);
    EXPECT_EQ (pairModeForEpoch (0), PairMode::easy);
    EXPECT_EQ (pairModeForEpoch (1), PairMode::hard);
}

TEST (Contrastive, PairBuildersFollowTheReferenceOffsetRules)
{
    torch::Tensor mel, motion;
    syntheticBatch (3, 30, mel, motion);
    std::mt19937_64 rng (7);
    for (int i = 0; i < 200; ++i)
    {
        const auto easy = buildPairs (mel, motion, PairMode::easy, 10.0, rng);
        EXPECT_GE (easy.start1, 0.0);
        EXPECT_LT (easy.start1, 20.0);
        EXPECT_TRUE (torch::equal (easy.motion2, easy.motion1.flip (0)));
        EXPECT_TRUE (torch::equal (easy.mel2[0], easy.mel1[2]));

        const auto hard = buildPairs (mel, motion, PairMode::hard, 10.0, rng);
        EXPECT_LT (hard.start1, 10.0);
        EXPECT_GE (hard.start2, hard.start1 + 10.0); // no overlap
        EXPECT_LT (hard.start2, 20.0);

        const auto superHard = buildPairs (mel, motion, PairMode::superHard, 10.0, rng);
        EXPECT_LT (superHard.start1, 15.0);
        EXPECT_GE (superHard.start2, superHard.start1);
        EXPECT_LT (superHard.start2, superHard.start1 + 4.5);
        for (const auto* p : { &easy, &hard, &superHard })
        {
            EXPECT_EQ (p->mel1.sizes(), (std::vector<int64_t> { 3, 900, 128 }));
            EXPECT_EQ (p->mel2.size (1), 900);
            EXPECT_EQ (p->motion1.sizes(), (std::vector<int64_t> { 3, 300, 13, 2 }));
            EXPECT_EQ (p->motion2.size (1), 300);
        }
        // Same sample for hard pairs: clip 2 is the sample's own later music.
        EXPECT_TRUE (torch::equal (hard.motion2,
                                   motion.slice (1, int64_t (30 * hard.start2), int64_t (30 * hard.start2) + 300)));
    }
}

TEST (Contrastive, ObjectiveIsTheFourTermBceAndAccuracyCountsFrames)
{
    const auto p11 = torch::tensor ({ 0.9f, 0.4f, 0.8f, 0.7f }).view ({ 1, 4, 1 });
    const auto p12 = torch::tensor ({ 0.1f, 0.6f, 0.2f, 0.3f }).view ({ 1, 4, 1 });
    EXPECT_DOUBLE_EQ (syncAccuracy (p11, p12), 6.0 / 8.0);

    torch::manual_seed (8);
    M2SNet net;
    torch::Tensor mel, motion;
    syntheticBatch (2, 3, mel, motion);
    std::mt19937_64 rng (1);
    const auto pairs = buildPairs (mel, motion, PairMode::easy, 1.0, rng);
    const auto out = contrastiveEvaluate (net, pairs);
    torch::NoGradGuard noGrad;
    auto m = [&] (const torch::Tensor& a, const torch::Tensor& b) { return net->forward (a, b).mean (1); };
    const auto expected =
        -(torch::log (m (pairs.mel1, pairs.motion1)).mean() + torch::log (1 - m (pairs.mel1, pairs.motion2)).mean()
          + torch::log (m (pairs.mel2, pairs.motion2)).mean() + torch::log (1 - m (pairs.mel2, pairs.motion1)).mean());
    EXPECT_NEAR (out.loss.item<double>(), expected.item<double>(), 1e-5);
}

TEST (Contrastive, ShortRunOnSyntheticPairsRaisesAccuracyAboveChance)
{
    torch::manual_seed (9);
    M2SNet net;
    torch::Tensor mel, motion;
    syntheticBatch (4, 2, mel, motion);
    ContrastiveRecipe recipe;
    recipe.learningRate = 3e-3;
    recipe.sampleSeconds = 2.0;
    recipe.clipSeconds = 0.5;
    auto adam = makeContrastiveOptimizer (net, recipe);
    std::mt19937_64 rng (recipe.seed);
    double first = 0.0, last = 0.0;
    for (int step = 0; step < 30; ++step)
    {
        const auto out =
            contrastiveTrainStep (net, *adam, buildPairs (mel, motion, PairMode::easy, recipe.clipSeconds, rng));
        first = step == 0 ? out.accuracy : first;
        last = step >= 25 ? last + out.accuracy / 5.0 : last;
    }
    std::printf ("contrastive accuracy: first step %.3f, mean of the last 5 steps %.3f\n", first, last);
    EXPECT_GT (last, 0.7); // chance is 0.5; measured 0.85-0.88 (GCC, 1-2 threads), 0.76 (clang's sanitized build)
}
