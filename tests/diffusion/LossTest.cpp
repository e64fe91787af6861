#include "ictus/Error.h"
#include "diffusion/Losses.h"
#include "diffusion/Sampler.h"

#include <gtest/gtest.h>

using namespace ictus;

namespace
{
/** (1, T, 26) with every value equal to `step` * frame index. */
torch::Tensor ramp (int T, float step)
{
    return (torch::arange (T, torch::kFloat32) * step).view ({ 1, T, 1 }).expand ({ 1, T, 26 }).contiguous();
}

float value (const torch::Tensor& t)
{
    return t.item<float>();
}

/** A one-layer denoiser of 8 frames: its zero-initialised output predicts x0 = 0 whatever it is given. */
DenoiserConfig tinyConfig()
{
    auto c = DenoiserConfig();
    c.layers = 1;
    c.latent = 32;
    c.ffn = 16;
    c.heads = 4;
    c.numFrames = 8;
    return c;
}
} // namespace

TEST (Losses, PerfectPredictionOfARampLeavesOnlyTheElbowAndHeadTerms)
{
    auto x = ramp (3, 0.01f);
    auto l = diffusionLosses (x, x, {}, LossWeights());
    EXPECT_FLOAT_EQ (value (l.reconstruction), 0.0f);
    EXPECT_FLOAT_EQ (value (l.velocity), 0.0f);
    EXPECT_NEAR (value (l.elbow), 1e-4, 1e-9);
    EXPECT_NEAR (value (l.head), 1e-4, 1e-9);
    EXPECT_NEAR (value (l.total), -0.1 * 1e-4 + 0.1 * 1e-4, 1e-10); // code sign: the elbow term is subtracted
    LossWeights paper;
    paper.elbowSign = ElbowSign::paper;
    EXPECT_NEAR (value (diffusionLosses (x, x, {}, paper).total), 0.1 * 1e-4 + 0.1 * 1e-4, 1e-10);
}

TEST (Losses, ReconstructionIsMaskedMeanOverFrames)
{
    auto x0 = torch::zeros ({ 1, 3, 26 });
    auto pred = x0.clone();
    pred[0][0].fill_ (1.0f);
    pred[0][1].fill_ (2.0f);
    auto mask = torch::tensor ({ { 1.0f, 1.0f, 0.0f } });
    EXPECT_FLOAT_EQ (value (diffusionLosses (pred, x0, mask, {}).reconstruction), (1.0f + 4.0f) / 2.0f);
    EXPECT_FLOAT_EQ (value (diffusionLosses (pred, x0, {}, {}).reconstruction), (1.0f + 4.0f) / 3.0f);
    EXPECT_FLOAT_EQ (value (diffusionLosses (pred, x0, mask, {}).mse), (26.0f + 4.0f * 26.0f) / 78.0f);
}

TEST (Losses, VelocityAndHeadTermsOfOneDisplacedValue)
{
    auto x0 = torch::zeros ({ 1, 3, 26 });
    auto pred = x0.clone();
    pred[0][1][0] = 1.0f; // head dimension 0, frame 1: +1 then -1
    auto l = diffusionLosses (pred, x0, {}, {});
    EXPECT_FLOAT_EQ (value (l.velocity), 2.0f / (2 * 26));
    EXPECT_FLOAT_EQ (value (l.head), 2.0f / (2 * 10));
    EXPECT_FLOAT_EQ (value (l.elbow), 0.0f);
    EXPECT_NEAR (value (l.total), value (l.reconstruction) + 0.1 * 2.0 / 52 + 0.1 * 0.1, 1e-6);
}

TEST (Losses, ElbowTermIsClampedAt2e4)
{
    auto x0 = torch::zeros ({ 1, 2, 26 });
    auto pred = x0.clone();
    pred[0][1].narrow (0, 14, 8).fill_ (1.0f); // elbows and wrists (joints 7-10) move by 1
    auto l = diffusionLosses (pred, x0, {}, {});
    EXPECT_FLOAT_EQ (value (l.elbow), 1.0f);
    const double expected = value (l.reconstruction) + 0.1 * value (l.velocity) - 0.1 * 2e-4;
    EXPECT_NEAR (value (l.total), expected, 1e-6);
}

TEST (Losses, FeatureTermIsL1OfEncodedMotion)
{
    auto x0 = torch::zeros ({ 1, 2, 26 });
    auto pred = torch::full ({ 1, 2, 26 }, 0.5f);
    auto l = diffusionLosses (pred, x0, {}, {}, [] (const torch::Tensor& m) { return m * 2.0; });
    EXPECT_FLOAT_EQ (value (l.feature), 1.0f);
}

TEST (Losses, RefusesMismatchedShapes)
{
    EXPECT_THROW (diffusionLosses (torch::zeros ({ 1, 3, 26 }), torch::zeros ({ 1, 4, 26 }), {}, {}), Error);
}

TEST (Losses, WholeSampleDropoutZeroesEntireSamplesAtTheRate)
{
    auto gen = seededGenerator (5);
    auto f = torch::ones ({ 2000, 10, 4 });
    auto d = dropCondition (f, TrainingSwitches(), gen);
    auto perSample = d.sum ({ 1, 2 });
    EXPECT_TRUE (((perSample == 0) | (perSample == 40)).all().item<bool>()); // never a partial sample
    EXPECT_NEAR ((perSample == 0).to (torch::kFloat32).mean().item<float>(), 0.1, 0.02);
}

TEST (Losses, FaithfulFrameDropoutZeroesSingleFrames)
{
    auto gen = seededGenerator (6);
    TrainingSwitches s;
    s.faithfulFrameDropout = true;
    auto d = dropCondition (torch::ones ({ 200, 50, 4 }), s, gen);
    auto perFrame = d.sum (2);
    EXPECT_TRUE (((perFrame == 0) | (perFrame == 4)).all().item<bool>());
    EXPECT_NEAR ((perFrame == 0).to (torch::kFloat32).mean().item<float>(), 0.1, 0.01);
    auto perSample = d.sum ({ 1, 2 });
    EXPECT_GT (((perSample > 0) & (perSample < 200)).sum().item<int64_t>(), 150); // partial samples
}

TEST (Losses, GivenFramesAreLeadingRunsDrawnAtTheDropoutRate)
{
    auto gen = seededGenerator (3);
    const int batch = 4000;
    auto given = drawGivenFrames (batch, 10, 4, 0.25, gen);
    ASSERT_EQ (given.sizes(), at::IntArrayRef ({ batch, 10 }));
    EXPECT_TRUE (
        torch::equal (given.narrow (1, 1, 9) - given.narrow (1, 0, 9) <= 0, torch::ones ({ batch, 9 }, torch::kBool)))
        << "each sample is given a leading run of frames, nothing after a gap";
    auto counts = given.sum (1);
    for (int k = 0; k <= 4; ++k)
    {
        const double share = (counts == k).sum().item<double>() / batch;
        EXPECT_NEAR (share, k == 0 ? 0.25 : 0.75 / 4, 0.03) << k << " frames given";
    }
    EXPECT_EQ (counts.max().item<float>(), 4.0f);
    EXPECT_EQ (drawGivenFrames (100, 5, 90, 0.0, gen).sum (1).max().item<float>(), 4.0f)
        << "at least one frame is left to learn";
}

TEST (Losses, BoneTermBelowANoiseLevelCountsOnlyTheSamplesDrawnBelowIt)
{
    Denoiser den (tinyConfig()); // zero-initialised output: predicts x0 = 0, whose limbs have no length
    GaussianDiffusion d;
    auto x0 = torch::rand ({ 64, 2, 26 });
    TrainingStepOptions o;
    o.switches.conditionDropout = 0.0;
    o.weights.bone = 1.0;
    const auto bone = [&] (double below)
    {
        o.weights.boneBelow = below;
        auto gen = seededGenerator (3); // the same draws of t each time
        return value (trainingStep (den, d, x0, torch::zeros ({ 64, 2, 64 }), o, gen).bone);
    };
    const auto all = bone (1.0);
    EXPECT_GT (all, 0.0f);
    EXPECT_FLOAT_EQ (bone (0.0), 0.0f) << "no sample is drawn below t = 0";
    const auto low = bone (0.5);
    EXPECT_GT (low, 0.0f);
    EXPECT_NE (low, all) << "half of 64 samples' t, each with its own x0";
}

TEST (Losses, AContextModelIsNotScoredOnTheFramesItIsGiven)
{
    auto c = tinyConfig();
    c.contextFrames = 1;
    Denoiser den (c); // zero-initialised output: predicts x0 = 0 whatever it is given
    GaussianDiffusion d;
    auto x0 = torch::ones ({ 1, 2, 26 });
    x0[0][0] = 100.0;
    TrainingStepOptions o;
    o.switches.conditionDropout = 0.0;
    o.contextDropout = 0.0; // frame 0 is always given
    auto gen = seededGenerator (1);
    EXPECT_FLOAT_EQ (value (trainingStep (den, d, x0, torch::zeros ({ 1, 2, 64 }), o, gen).reconstruction), 1.0f);
    o.contextDropout = 1.0; // never given: both frames are scored
    EXPECT_FLOAT_EQ (value (trainingStep (den, d, x0, torch::zeros ({ 1, 2, 64 }), o, gen).reconstruction),
                     (10000.0f + 1.0f) / 2.0f);
    o.switches.faithfulMask60 = true;
    EXPECT_THROW (trainingStep (den, d, x0, torch::zeros ({ 1, 2, 64 }), o, gen), Error);
}

TEST (SampleDraws, ASamplesDrawsDependOnItsKeyNotOnTheBatchItIsIn)
{
    SampleDraws four ({ 11, 12, 13, 14 }), front ({ 11, 12 }), back ({ 13, 14 });
    for (int call = 0; call < 3; ++call) // successive draws stay in step, too
    {
        const auto whole = four.randn ({ 5, 2 });
        EXPECT_EQ (whole.sizes(), (std::vector<int64_t> { 4, 5, 2 }));
        EXPECT_TRUE (torch::equal (whole, torch::cat ({ front.randn ({ 5, 2 }), back.randn ({ 5, 2 }) })))
            << "call " << call;
    }
    const auto t = four.randint (0, 1000);
    EXPECT_EQ (t.sizes(), (std::vector<int64_t> { 4 }));
    EXPECT_TRUE (torch::equal (t, torch::cat ({ front.randint (0, 1000), back.randint (0, 1000) })));
    EXPECT_FALSE (torch::equal (t[0], t[1])) << "different keys, different draws";
}

TEST (SampleDraws, ATrainingStepWithKeysGivesEachSampleTheSameLossInAnyBatch)
{
    torch::manual_seed (3);
    DenoiserConfig c;
    c.layers = 1;
    c.latent = 32;
    c.ffn = 16;
    c.heads = 4;
    c.numFrames = 8;
    Denoiser den (c);
    GaussianDiffusion d (100, Prediction::epsilon); // the zero-initialised output scores each sample's own noise
    const auto x0 = torch::randn ({ 4, 8, 26 }), music = torch::randn ({ 4, 8, 64 });
    TrainingStepOptions o;
    o.weights.velocity = o.weights.elbow = o.weights.head =
        0.0; // per-sample means: the batch's is the mean of its halves'
    auto gen = seededGenerator (1);
    o.sampleKeys = { 7, 8, 9, 10 };
    const auto whole = value (trainingStep (den, d, x0, music, o, gen).reconstruction);
    o.sampleKeys = { 7, 8 };
    const auto front = value (trainingStep (den, d, x0.slice (0, 0, 2), music.slice (0, 0, 2), o, gen).reconstruction);
    o.sampleKeys = { 9, 10 };
    const auto back = value (trainingStep (den, d, x0.slice (0, 2, 4), music.slice (0, 2, 4), o, gen).reconstruction);
    EXPECT_NEAR (whole, (front + back) / 2.0f, 1e-6f * whole);
    o.sampleKeys = { 7, 8, 9 };
    EXPECT_THROW (trainingStep (den, d, x0, music, o, gen), Error) << "a key per sample";
}

TEST (Losses, BoneTermIsZeroForAMotionMovedRigidlyAndCountsAStretchedLimb)
{
    auto x0 = torch::rand ({ 2, 4, 26 });
    LossWeights w;
    w.bone = 2.0;
    auto shifted = x0 + torch::tensor ({ 0.3f, -0.2f }).repeat ({ 13 }); // every joint moved alike: no limb changes
    auto rigid = diffusionLosses (shifted, x0, {}, w);
    EXPECT_NEAR (value (rigid.bone), 0.0f, 1e-6);

    auto zero = torch::zeros ({ 1, 2, 26 });
    auto stretched = zero.clone();
    stretched[0][1][2 * 10] = 0.5f; // the right wrist 0.5 away from its elbow in frame 1: limb (8, 10) of 12
    auto l = diffusionLosses (stretched, zero, {}, w);
    const double length = std::sqrt (0.25 + 1e-8) - std::sqrt (1e-8);
    EXPECT_NEAR (value (l.bone), length * length / (2 * 12), 1e-6);
    w.velocity = w.elbow = w.head = 0.0;
    EXPECT_NEAR (value (diffusionLosses (stretched, zero, {}, w).total),
                 value (l.reconstruction) + 2.0 * value (l.bone), 1e-6);
    EXPECT_FLOAT_EQ (value (diffusionLosses (stretched, zero, {}, {}).bone), 0.0f); // off by default, as the reference
}

TEST (Losses, BoneTermAveragesOnlyOverTheSamplesItIsGivenAndIsZeroForNone)
{
    LossWeights w;
    w.bone = 1.0;
    auto zero = torch::zeros ({ 2, 2, 26 });
    auto stretched = zero.clone();
    stretched[1][1][2 * 10] = 0.5f; // only the second sample's right wrist leaves its elbow
    const auto all = value (diffusionLosses (stretched, zero, {}, w).bone);
    const auto second = value (diffusionLosses (stretched, zero, {}, w, {}, {}, torch::tensor ({ 0.0f, 1.0f })).bone);
    const auto first = value (diffusionLosses (stretched, zero, {}, w, {}, {}, torch::tensor ({ 1.0f, 0.0f })).bone);
    EXPECT_GT (all, 0.0f);
    EXPECT_NEAR (second, 2.0f * all, 1e-6) << "the mean over the one sample given, not over the batch";
    EXPECT_NEAR (first, 0.0f, 1e-6);
    EXPECT_FLOAT_EQ (value (diffusionLosses (stretched, zero, {}, w, {}, {}, torch::zeros ({ 2 })).bone), 0.0f);
}

TEST (Losses, BoneTermPullsAStretchedLimbBackToItsLength)
{
    auto x0 = torch::rand ({ 1, 3, 26 });
    auto pred = x0.clone();
    pred.index_put_ ({ 0, torch::indexing::Slice(), 2 * 10 },
                     pred.index ({ 0, torch::indexing::Slice(), 2 * 10 }) + 0.4f);
    pred.requires_grad_ (true);
    LossWeights w;
    w.reconstruction = w.velocity = w.elbow = w.head = w.feature = 0.0;
    w.bone = 1.0;
    diffusionLosses (pred, x0, {}, w).total.backward();
    auto stepped = (pred - 0.5 * pred.grad()).detach();
    EXPECT_LT (value (limbLengths (stepped).sub (limbLengths (x0)).abs().max()),
               value (limbLengths (pred.detach()).sub (limbLengths (x0)).abs().max()));

    auto collapsed = torch::zeros ({ 1, 1, 26 }, torch::requires_grad()); // every limb of length 0
    limbLengths (collapsed).sum().backward();
    EXPECT_TRUE (torch::isfinite (collapsed.grad()).all().item<bool>());
}

TEST (Losses, BoneTermMeasuresLimbsInCoordinatesNotInTheNormalizedOffsetsFromTheMeanPose)
{
    // x0 is the mean pose itself (normalized: all zeros); the prediction is that pose turned a quarter turn about the
    // origin, which keeps every limb's length: no bone error once the motion is mapped back to coordinates.
    const double scale = 0.07;
    auto pose = torch::rand ({ 1, 2, 13, 2 }); // two frames: the losses need a velocity
    auto turned = torch::stack ({ -pose.select (3, 1), pose.select (3, 0) }, 3);
    const auto mean = pose.reshape ({ 1, 2, 26 });
    auto normalized = [&] (const torch::Tensor& x) { return (x.reshape ({ 1, 2, 26 }) - mean) / scale; };
    const MotionFeatureFn toCoordinates = [&] (const torch::Tensor& x) { return (x * scale + mean) / scale; };
    LossWeights w;
    w.bone = 1.0;
    const auto x0 = normalized (pose), pred = normalized (turned);
    EXPECT_NEAR (value (diffusionLosses (pred, x0, {}, w, {}, toCoordinates).bone), 0.0f, 1e-6);
    EXPECT_GT (value (diffusionLosses (pred, x0, {}, w).bone), 1e-3) << "the offsets' lengths are not the limbs'";
}
