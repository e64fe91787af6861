#include "ictus/Error.h"
#include "diffusion/LongForm.h"
#include "diffusion/Sampler.h"
#include "TestModels.h"

#include <gtest/gtest.h>

using namespace ictus;

namespace
{
struct Fixture
{
    Denoiser den { test::smallDenoiser (64) };
    GaussianDiffusion diffusion;
    MusicCondition cond, uncond;
    torch::Tensor xT;

    Fixture()
    {
        test::randomizeParameters (*den, 11);
        torch::NoGradGuard noGrad;
        cond = den->encode (torch::randn ({ 1, 40, 64 }));
        uncond = den->unconditional (1);
        xT = torch::randn ({ 1, 40, 26 });
    }

    torch::Tensor sample (double guidance, int steps = 10, uint64_t seed = 1, double eta = 0.0, double low = 0.0,
                          double high = 1.0, std::vector<int> alwaysGuided = {})
    {
        SampleOptions o;
        o.steps = steps;
        o.guidance = guidance;
        o.eta = eta;
        o.guidanceLow = low;
        o.guidanceHigh = high;
        o.alwaysGuided = std::move (alwaysGuided);
        auto gen = seededGenerator (seed);
        return ddimSample (den, diffusion, cond, &uncond, xT, o, gen);
    }

    /** The plain conditional DDIM loop, written out from the definition. */
    torch::Tensor conditionalByHand (const MusicCondition& c, int steps)
    {
        torch::NoGradGuard noGrad;
        auto ts = respacedTimesteps (1000, steps, Spacing::evenly);
        auto x = xT;
        for (size_t i = 0; i < ts.size(); ++i)
        {
            auto x0 = den->forward (x, torch::tensor ({ ts[i] }), c);
            x = diffusion.ddimStep (x, x0, ts[i], i + 1 < ts.size() ? ts[i + 1] : -1, 0.0, {});
        }
        return x;
    }
};
} // namespace

TEST (Sampler, GuidanceIsTheUnconditionalPredictionPushedTowardsTheConditionalOneByTheScale)
{
    Fixture f;
    torch::NoGradGuard noGrad;
    auto ts = respacedTimesteps (1000, 10, Spacing::evenly);
    auto x = f.xT;
    for (size_t i = 0; i < ts.size(); ++i)
    {
        const auto t = torch::tensor ({ ts[i] });
        const auto c = f.den->forward (x, t, f.cond), u = f.den->forward (x, t, f.uncond);
        x = f.diffusion.ddimStep (x, u + (c - u) * 2.5, ts[i], i + 1 < ts.size() ? ts[i + 1] : -1, 0.0, {});
    }
    EXPECT_TRUE (torch::equal (f.sample (2.5), x)) << "written out from the definition, to the bit";
}

TEST (Sampler, GuidanceScaleOneEqualsConditionalSampling)
{
    Fixture f;
    auto guided = f.sample (1.0);
    EXPECT_TRUE (torch::equal (guided, f.conditionalByHand (f.cond, 10)));
    EXPECT_GT (guided.abs().max().item<float>(), 1e-3f);
}

TEST (Sampler, GuidanceScaleZeroIsUnconditionalAndTwoDiffers)
{
    Fixture f;
    EXPECT_LT ((f.sample (0.0) - f.conditionalByHand (f.uncond, 10)).abs().max().item<float>(), 1e-5f);
    EXPECT_GT ((f.sample (2.0) - f.sample (1.0)).abs().max().item<float>(), 1e-3f);
}

TEST (Sampler, GuidanceIntervalGuidesOnlyTheStepsInsideIt)
{
    Fixture f;
    const auto guided = f.sample (2.0), plain = f.sample (1.0);
    EXPECT_TRUE (torch::equal (f.sample (2.0, 10, 1, 0.0, 0.05, 0.06), plain))
        << "an interval holding no step's t (0, 111, 222, ...) is plain sampling";
    EXPECT_TRUE (torch::equal (f.sample (2.0, 10, 1, 0.0, 0.0, 1.0), guided)) << "the whole range is ordinary guidance";
    const auto early = f.sample (2.0, 10, 1, 0.0, 0.5, 1.0), late = f.sample (2.0, 10, 1, 0.0, 0.0, 0.5);
    for (const auto& partial : { early, late })
    {
        EXPECT_GT ((partial - plain).abs().max().item<float>(), 1e-4f);
        EXPECT_GT ((partial - guided).abs().max().item<float>(), 1e-4f);
    }
    SampleOptions bad;
    bad.guidanceLow = 0.6;
    bad.guidanceHigh = 0.4;
    EXPECT_THROW (bad.validate (1000), Error);
}

TEST (Sampler, AlwaysGuidedKeypointsAreGuidedOutsideTheIntervalAndTheOthersAreNot)
{
    Fixture f;
    // one step lands on its x0: the left arm's coordinates (keypoints 7 and 9: columns 14, 15, 18, 19) are the
    // guided x0's, the rest the conditional x0's, though no step lies in the interval
    const auto mixed = f.sample (2.0, 1, 1, 0.0, 0.05, 0.06, { 7, 9 });
    const auto guided = f.sample (2.0, 1), plain = f.sample (1.0, 1);
    auto arm = torch::zeros ({ 26 }, torch::kBool);
    for (int c : { 14, 15, 18, 19 })
        arm[c] = true;
    const auto expected = torch::where (arm, guided, plain);
    EXPECT_TRUE (torch::allclose (mixed, expected, 1e-6, 1e-6)) << (mixed - expected).abs().max().item<float>();
    EXPECT_GT ((guided - plain).index ({ "...", arm }).abs().max().item<float>(), 1e-4f) << "guidance shows there";
    // over many steps: neither the interval alone nor guidance throughout; inside the interval everything is guided
    const auto interval = f.sample (2.0, 10, 1, 0.0, 0.0, 0.5), both = f.sample (2.0, 10, 1, 0.0, 0.0, 0.5, { 7, 9 });
    EXPECT_GT ((both - interval).abs().max().item<float>(), 1e-4f);
    EXPECT_GT ((both - f.sample (2.0)).abs().max().item<float>(), 1e-4f);
    EXPECT_TRUE (torch::equal (f.sample (2.0, 10, 1, 0.0, 0.0, 1.0, { 7, 9 }), f.sample (2.0)))
        << "every step in the interval: ordinary guidance";
    EXPECT_TRUE (torch::equal (f.sample (1.0, 10, 1, 0.0, 0.0, 0.5, { 7, 9 }), f.sample (1.0))) << "scale 1: none";
    for (int bad : { -1, 13 })
    {
        SampleOptions o;
        o.alwaysGuided = { 7, bad };
        EXPECT_THROW (o.validate (1000), Error) << bad;
    }
}

TEST (Sampler, GuidanceScalesHoldTheScaleInsideTheIntervalAndAtTheAlwaysGuidedKeypointsOnly)
{
    const auto scales = guidanceScales (torch::tensor ({ 0.25, 0.75 }), 3.0, 0.0, 0.5, { 1 }, 26);
    ASSERT_EQ (scales.sizes(), (std::vector<int64_t> { 2, 1, 26 }));
    EXPECT_TRUE (torch::equal (scales[0], torch::full ({ 1, 26 }, 3.0f))) << "t / T 0.25 lies in [0, 0.5]";
    auto outside = torch::ones ({ 1, 26 });
    outside.narrow (1, 2, 2).fill_ (3.0f); // keypoint 1's x and y
    EXPECT_TRUE (torch::equal (scales[1], outside));
    EXPECT_THROW (guidanceScales (torch::tensor ({ 0.5 }), 2.0, 0.0, 1.0, { 13 }, 26), Error);
}

TEST (Sampler, GuidanceWithoutAnUnconditionalBranchIsRefused)
{
    Fixture f;
    SampleOptions o;
    o.guidance = 3.0;
    auto gen = seededGenerator (0);
    EXPECT_THROW (ddimSample (f.den, f.diffusion, f.cond, nullptr, f.xT, o, gen), Error);
    o.guidance = 1.0;
    o.steps = 0;
    EXPECT_THROW (ddimSample (f.den, f.diffusion, f.cond, nullptr, f.xT, o, gen), Error);
}

TEST (Sampler, EtaZeroIgnoresTheSeedAndEtaOneUsesIt)
{
    Fixture f;
    EXPECT_TRUE (torch::equal (f.sample (1.0, 10, 1), f.sample (1.0, 10, 2)));
    EXPECT_TRUE (torch::equal (f.sample (1.0, 10, 3, 1.0), f.sample (1.0, 10, 3, 1.0)));
    EXPECT_FALSE (torch::equal (f.sample (1.0, 10, 3, 1.0), f.sample (1.0, 10, 4, 1.0)));
}

TEST (Sampler, KnownPrefixIsKeptExactly)
{
    Fixture f;
    auto known = torch::randn ({ 1, 12, 26 });
    SampleOptions o;
    o.steps = 5;
    auto gen = seededGenerator (0);
    auto x = ddimSample (f.den, f.diffusion, f.cond, nullptr, f.xT, o, gen, known);
    EXPECT_TRUE (torch::equal (x.narrow (1, 0, 12), known));
}

TEST (Sampler, AContextModelIsGivenTheKnownFramesClean)
{
    Fixture f;
    auto config = f.den->config;
    config.contextFrames = 12;
    Denoiser context (config);
    torch::NoGradGuard noGrad;
    auto target = context->named_parameters();
    for (const auto& p : f.den->named_parameters())
        target[p.key()].copy_ (p.value());
    auto known = torch::randn ({ 1, 12, 26 });
    SampleOptions o;
    o.steps = 5;
    o.guidance = 2.0;
    const auto sample = [&] (Denoiser& den)
    {
        auto gen = seededGenerator (0);
        return ddimSample (den, f.diffusion, f.cond, &f.uncond, f.xT, o, gen, known);
    };
    const auto plain = sample (f.den);
    EXPECT_TRUE (torch::allclose (sample (context), plain, 1e-4, 1e-5)) << "a zero context embedding changes nothing";
    context->context_embed->weight.normal_ (0.0, 0.2);
    const auto read = sample (context);
    EXPECT_TRUE (torch::equal (read.narrow (1, 0, 12), known));
    EXPECT_GT ((read - plain).narrow (1, 12, 28).abs().max().item<float>(), 1e-3f)
        << "the known frames reach the network";
    // a model trained with 8 context frames is given only the first 8 of the 12 known ones (the rest is inpainted)
    context->config.contextFrames = 8;
    const auto eight = sample (context);
    EXPECT_TRUE (torch::equal (eight.narrow (1, 0, 12), known));
    EXPECT_GT ((eight - read).narrow (1, 12, 28).abs().max().item<float>(), 1e-4f) << "12 known frames, 8 given";
}

TEST (Sampler, CallbackCancelsBeforeAStep)
{
    Fixture f;
    SampleOptions o;
    int calls = 0;
    auto gen = seededGenerator (0);
    auto x = ddimSample (f.den, f.diffusion, f.cond, nullptr, f.xT, o, gen, {},
                         [&] (int i, int)
                         {
                             ++calls;
                             return i < 3;
                         });
    EXPECT_FALSE (x.defined());
    EXPECT_EQ (calls, 4);
}

TEST (Sampler, LongFormIsDeterministicPerSeed)
{
    Denoiser den (test::smallDenoiser (64));
    test::randomizeParameters (*den, 12);
    GaussianDiffusion d;
    LongFormOptions o;
    o.window = 60;
    o.sample.steps = 4;
    auto mel = test::syntheticMel (600);
    auto a = generateLongForm (den, d, test::cheapFeaturizer(), mel, {}, o);
    auto b = generateLongForm (den, d, test::cheapFeaturizer(), mel, {}, o);
    o.seed = 9;
    auto c = generateLongForm (den, d, test::cheapFeaturizer(), mel, {}, o);
    EXPECT_EQ (a.sizes(), (std::vector<int64_t> { 200, 26 }));
    EXPECT_TRUE (torch::equal (a, b));
    EXPECT_FALSE (torch::equal (a, c));
}

TEST (Sampler, WindowPlanCoversThePieceWithTheFewestEqualOverlappingWindows)
{
    auto plan = planWindows (0, 1800, 900, 225); // 60 s in 30-s windows: 3 of 750 frames, not 3 of 900
    ASSERT_EQ (plan.size(), 3u);
    for (size_t i = 0; i < plan.size(); ++i)
    {
        EXPECT_EQ (plan[i].end - plan[i].start, 750) << i;
        EXPECT_EQ (plan[i].known, i == 0 ? 0 : 225) << i;
        if (i > 0)
        {
            EXPECT_EQ (plan[i].start, plan[i - 1].end - 225) << i;
        }
    }
    EXPECT_EQ (plan.back().end, 1800);
    int covered = 0;
    for (const auto& w : planWindows (0, 18000, 120, 30))
    {
        EXPECT_LE (w.end - w.start, 120);
        EXPECT_EQ (w.start + w.known, covered)
            << "each window starts where the motion so far ends, less its known frames";
        covered = w.end;
    }
    EXPECT_EQ (covered, 18000);
    EXPECT_TRUE (planWindows (50, 50, 100, 25).empty());
    EXPECT_EQ (planWindows (0, 60, 100, 25).size(), 1u);
}

TEST (Sampler, WindowPlanExtendsWithAWholeWindowOfWhichTheExistingPartIsKnown)
{
    auto plan = planWindows (1170, 1200, 180, 45); // one more second of a piece in 6-s windows
    ASSERT_EQ (plan.size(), 1u);
    EXPECT_EQ (plan[0].start, 1020);
    EXPECT_EQ (plan[0].end, 1200);
    EXPECT_EQ (plan[0].known, 150);
    plan = planWindows (20, 50, 180, 45); // the whole piece is shorter than the overlap plus the new part
    ASSERT_EQ (plan.size(), 1u);
    EXPECT_EQ (plan[0].start, 0);
    EXPECT_EQ (plan[0].known, 20);
}

TEST (Sampler, WindowPlanDrawsAFewNewFramesAfterOnlyTheContextGiven)
{
    auto plan = planWindows (1170, 1200, 180, 45, 90); // a second more: fewer new frames than the overlap
    ASSERT_EQ (plan.size(), 1u);
    EXPECT_EQ (plan[0].start, 1080);
    EXPECT_EQ (plan[0].end, 1200);
    EXPECT_EQ (plan[0].known, 90);
    plan = planWindows (50, 58, 180, 45, 90); // less motion so far than the context
    ASSERT_EQ (plan.size(), 1u);
    EXPECT_EQ (plan[0].start, 0);
    EXPECT_EQ (plan[0].known, 50);
    plan = planWindows (1150, 1200, 180, 45, 90); // as many new frames as the overlap or more: whole windows
    ASSERT_EQ (plan.size(), 1u);
    EXPECT_EQ (plan[0].start, 1020);
    EXPECT_EQ (plan[0].known, 130);
    EXPECT_TRUE (planWindows (50, 50, 180, 45, 90).empty());
}
