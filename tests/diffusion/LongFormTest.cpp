// Motion of any length and incremental generation, with a tiny denoiser (2 layers, width 32, 120-frame windows)
// trained here for a few hundred steps on smooth synthetic motion so that its samples are smooth: a seam would
// then show as a jump larger than the steps inside windows. The music encoder is replaced by a cheap pooling
// featurizer (the same 3:1 frame alignment) so that a 10-minute input runs in CI time on 2 cores.
#include "ictus/Error.h"
#include "diffusion/Framing.h"
#include "diffusion/Losses.h"
#include "TestModels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <malloc.h>

using namespace ictus;

namespace
{
constexpr int window = 120, overlap = 30;

/** How much larger than the largest in-window step a join may be: not at all (the criterion). The tiny model is
    seeded before it is built, so every test process trains the same one (measured: joins 0.0102 against in-window
    maxima of 0.031-0.033 in both seam tests). */
constexpr float joinTolerance = 1.0f;

struct Trained
{
    Denoiser den { test::smallDenoiser (window) };
    GaussianDiffusion diffusion;
};

Trained& trained()
{
    static Trained* t = []
    {
        torch::manual_seed (21); // before the model exists: libtorch's default generator starts from a random seed
        auto* r = new Trained();
        auto gen = seededGenerator (21);
        torch::optim::Adam adam (r->den->parameters(), torch::optim::AdamOptions (2e-3));
        auto features =
            test::cheapFeaturizer() (test::syntheticMel (3 * window).unsqueeze (0)).expand ({ 16, window, 64 });
        TrainingStepOptions o;
        float last = 0;
        for (int step = 0; step < 300; ++step)
        {
            auto x0 = test::syntheticMotion (16, window, gen);
            auto terms = trainingStep (r->den, r->diffusion, x0, features, o, gen);
            adam.zero_grad();
            terms.total.backward();
            torch::nn::utils::clip_grad_norm_ (r->den->parameters(), 0.5);
            adam.step();
            last = terms.reconstruction.item<float>();
        }
        std::printf ("[long-form] tiny model trained 300 steps, last x0 loss %.3g\n", last);
        return r;
    }();
    return *t;
}

LongFormOptions options()
{
    LongFormOptions o;
    o.window = window;
    o.overlap = overlap;
    o.sample.steps = 10;
    o.seed = 3;
    return o;
}

/** Largest per-frame step max_d |x[t+1] - x[t]| at the given boundary frames and elsewhere. */
std::pair<float, float> boundaryAndInnerSteps (const torch::Tensor& x, const std::vector<WindowPlan>& plan)
{
    auto steps = (x.narrow (0, 1, x.size (0) - 1) - x.narrow (0, 0, x.size (0) - 1)).abs().amax (1);
    auto isBoundary = torch::zeros ({ steps.size (0) }, torch::kBool);
    for (const auto& w : plan)
        if (w.known > 0)
            isBoundary[w.start + w.known - 1] = true;
    return { steps.masked_select (isBoundary).max().item<float>(),
             steps.masked_select (~isBoundary).max().item<float>() };
}

/** Bytes of heap in use now (small blocks and mmapped ones: libtorch's CPU tensors are malloc'd). */
double heapInUse()
{
    const auto m = mallinfo2();
    return double (m.uordblks + m.hblkhd);
}

/** The most heap in use during a generation (sampled at every denoising step) beyond what was in use before it, less
 * its output. */
double generationPeakBytes (int seconds)
{
    auto& t = trained();
    auto mel = test::syntheticMel (seconds * 90);
    const double before = heapInUse();
    double peak = before;
    LongFormControl control { [&] (double) { peak = std::max (peak, heapInUse()); } };
    auto x = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, {}, options(), control);
    return peak - before - double (x.numel() * x.element_size());
}
} // namespace

TEST (LongForm, MemoryDoesNotGrowWithTheLengthOfThePiece)
{
    const double twoMinutes = generationPeakBytes (120), tenMinutes = generationPeakBytes (600);
    std::printf ("[long-form] peak heap beyond the output: 2 min %.2f MB, 10 min %.2f MB\n", twoMinutes / 1e6,
                 tenMinutes / 1e6);
    EXPECT_LT (tenMinutes, twoMinutes + 1.0e6) << "more than 1 MB more for 5 times the length";
}

TEST (LongForm, TenMinutesGive18000FramesWithoutSeams)
{
    auto& t = trained();
    auto mel = test::syntheticMel (10 * 60 * 90);
    auto o = options();
    double lastProgress = -1;
    bool monotonic = true;
    LongFormControl control { [&] (double p)
                              {
                                  monotonic = monotonic && p >= lastProgress;
                                  lastProgress = p;
                              } };
    auto x = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, {}, o, control);
    ASSERT_EQ (x.sizes(), (std::vector<int64_t> { 18000, 26 }));
    EXPECT_TRUE (torch::isfinite (x).all().item<bool>());
    auto plan = planWindows (0, 18000, window, overlap);
    auto [boundary, inner] = boundaryAndInnerSteps (x, plan);
    std::printf ("[long-form] %zu windows: largest step at boundaries %.4g, inside windows %.4g\n", plan.size(),
                 boundary, inner);
    EXPECT_LE (boundary, joinTolerance * inner);
    EXPECT_TRUE (monotonic);
    EXPECT_DOUBLE_EQ (lastProgress, 1.0);
}

TEST (LongForm, APieceInEqualShorterWindowsJoinsWithoutSeams)
{
    auto& t = trained();
    auto x =
        generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), test::syntheticMel (30 * 90), {}, options());
    auto plan = planWindows (0, 900, window, overlap);
    ASSERT_EQ (plan.size(), 10u);
    ASSERT_LT (plan[0].end - plan[0].start, window) << "30 s would need 10 windows of 117 frames, not whole ones";
    auto [boundary, inner] = boundaryAndInnerSteps (x, plan);
    std::printf ("[long-form] 30 s in %zu windows of %d: largest step at joins %.4g, inside windows %.4g\n",
                 plan.size(), plan[0].end - plan[0].start, boundary, inner);
    EXPECT_LE (boundary, joinTolerance * inner);
}

TEST (LongForm, HeldFramingContinuesAPastAtItsOwnWidthAndHeightWhereFreeFramingReturnsToTheModels)
{
    // a past of 4 s zoomed in by 30 % across and 15 % up and down (as a camera above would show it), then 8 s more:
    // held, the new motion keeps the past's width and height; free, the tiny model draws its bodies at the size it
    // was trained on
    auto& t = trained();
    auto o = options();
    const auto mel = test::syntheticMel (12 * 90);
    auto past = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel.narrow (0, 0, 4 * 90), {}, o);
    const auto modelSize = torsoSize (past.unsqueeze (0), {});
    past = holdFraming (past.unsqueeze (0), modelSize * torch::tensor ({ { 1.3f, 1.15f } }), {})[0];
    auto sizeAfterPast = [&] (bool hold)
    {
        o.holdFraming = hold;
        const auto x = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, past, o);
        return torsoSize (x.narrow (0, past.size (0), x.size (0) - past.size (0)).unsqueeze (0), {})[0] / modelSize[0];
    };
    const auto held = sizeAfterPast (true), free = sizeAfterPast (false);
    std::printf ("[long-form] torso width, height after a past zoomed to 1.3, 1.15: held %.3f, %.3f, free %.3f, %.3f "
                 "(of the model's)\n",
                 held[0].item<double>(), held[1].item<double>(), free[0].item<double>(), free[1].item<double>());
    EXPECT_NEAR (held[0].item<double>(), 1.3, 0.01);
    EXPECT_NEAR (held[1].item<double>(), 1.15, 0.01);
    EXPECT_LT (free[0].item<double>(), 1.2)
        << "the tiny model kept the past's size by itself: the test cannot tell held from free";
}

TEST (LongForm, ExtendKeepsThePastAndContinuesSeamlessly)
{
    auto& t = trained();
    auto mel = test::syntheticMel (90 * 40); // 40 s, arriving in pieces of 7, 13 and 20 s
    auto o = options();
    torch::Tensor sofar;
    std::vector<WindowPlan> plan;
    for (int seconds : { 7, 20, 40 })
    {
        auto part = mel.narrow (0, 0, 90 * seconds);
        auto more = planWindows (sofar.defined() ? int (sofar.size (0)) : 0, 30 * seconds, window, overlap);
        plan.insert (plan.end(), more.begin(), more.end());
        auto next = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), part, sofar, o);
        ASSERT_EQ (next.size (0), 30 * seconds);
        if (sofar.defined())
        {
            EXPECT_TRUE (torch::equal (next.narrow (0, 0, sofar.size (0)), sofar)) << "the past was regenerated";
        }
        sofar = next;
    }
    auto [boundary, inner] = boundaryAndInnerSteps (sofar, plan);
    std::printf ("[long-form] incremental: largest step at joins %.4g, elsewhere %.4g\n", boundary, inner);
    EXPECT_LE (boundary, joinTolerance * inner);
}

TEST (LongForm, ExtendingAFewFramesAtATimeDrawsThemAfterHalfAWindowWithoutSeams)
{
    auto& t = trained();
    auto mel = test::syntheticMel (90 * 8);
    auto o = options();
    ASSERT_EQ (o.extensionContextFrames(), window / 2);
    auto sofar = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel.narrow (0, 0, 90 * 4), {}, o);
    std::vector<WindowPlan> plan;
    for (int frames = 128; frames <= 240; frames += 8) // a stream's few frames (fewer than the overlap) at a time
    {
        auto more = planWindows (int (sofar.size (0)), frames, window, overlap, o.extensionContextFrames());
        ASSERT_EQ (more.size(), 1u);
        EXPECT_EQ (more[0].known, window / 2);
        plan.push_back (more[0]);
        o.frames = frames;
        auto next = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, sofar, o);
        ASSERT_EQ (next.size (0), frames);
        ASSERT_TRUE (torch::equal (next.narrow (0, 0, sofar.size (0)), sofar)) << "the past was regenerated";
        sofar = next;
    }
    auto [boundary, inner] = boundaryAndInnerSteps (sofar, plan);
    std::printf ("[long-form] a few frames at a time: largest step at joins %.4g, elsewhere %.4g\n", boundary, inner);
    EXPECT_LE (boundary, joinTolerance * inner);
    o.extensionContext = window; // as long as the window: no room for new frames
    EXPECT_THROW (generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, sofar, o), Error);
}

TEST (LongForm, AFrameLimitLeavesTheMelBeyondItAsLookAheadAndExtendsLater)
{
    auto& t = trained();
    auto mel = test::syntheticMel (90 * 12);
    auto o = options();
    o.frames = 300; // 10 s of the 12 the mel covers
    const auto ahead = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, {}, o);
    ASSERT_EQ (ahead.size (0), 300);
    const auto cut =
        generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel.narrow (0, 0, 900), {}, options());
    ASSERT_EQ (cut.size (0), 300);
    EXPECT_TRUE (torch::equal (ahead, cut))
        << "with a featurizer of no context, the limit is the same as cutting the mel";
    o.frames = 100; // fewer than exist: nothing is taken back
    EXPECT_TRUE (torch::equal (generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, ahead, o), ahead));
    o.frames = 0;
    const auto all = generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, ahead, o);
    ASSERT_EQ (all.size (0), 360);
    EXPECT_TRUE (torch::equal (all.narrow (0, 0, 300), ahead));
    o.frames = -1;
    EXPECT_THROW (generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), mel, {}, o), Error);
}

TEST (LongForm, CancelReturnsOnlyFinishedWindows)
{
    auto& t = trained();
    std::atomic<bool> cancel { false };
    int windowsSeen = 0;
    LongFormControl control { [&] (double p)
                              {
                                  if (p >= 2.0 / 10.0)
                                      cancel = true;
                                  ++windowsSeen;
                              },
                              &cancel };
    auto o = options();
    auto x =
        generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), test::syntheticMel (90 * 30), {}, o, control);
    EXPECT_LT (x.size (0), 900);
    EXPECT_GE (x.size (0), window);
    const auto plan = planWindows (0, 900, window, overlap);
    EXPECT_TRUE (std::any_of (plan.begin(), plan.end(), [&] (const WindowPlan& w) { return w.end == x.size (0); }))
        << "a partial window was returned: " << x.size (0) << " frames";
}

TEST (LongForm, RefusesWindowsLongerThanThePositionTable)
{
    auto& t = trained();
    auto o = options();
    o.window = window + 1;
    EXPECT_THROW (generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), test::syntheticMel (900), {}, o),
                  Error);
    o.window = window;
    o.overlap = window;
    EXPECT_THROW (generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), test::syntheticMel (900), {}, o),
                  Error);
    o.overlap = overlap;
    EXPECT_THROW (generateLongForm (t.den, t.diffusion, test::cheapFeaturizer(), test::syntheticMel (90),
                                    torch::zeros ({ 31, 26 }), o),
                  Error);
}

TEST (LongForm, TheMusicOfEachMinuteOfWindowsIsEncodedInOnePassWithItsMargins)
{
    auto& t = trained();
    const auto mel = test::syntheticMel (150 * 90); // 150 s: 4500 frames in windows of 120
    std::vector<std::pair<float, int64_t>> calls;   // each pass: its first mel value, its length
    const auto cheap = test::cheapFeaturizer();
    const MusicFeaturizer counting = [&] (const torch::Tensor& m)
    {
        calls.emplace_back (m[0][0][0].item<float>(), m.size (1));
        return cheap (m);
    };
    auto o = options();
    o.sample.steps = 1;
    EXPECT_EQ (generateLongForm (t.den, t.diffusion, counting, mel, {}, o).size (0), 4500);
    const auto plan = planWindows (0, 4500, window, overlap);
    ASSERT_EQ (calls.size(), 3u) << plan.size() << " windows: a pass a minute";
    int64_t covered = 0;
    for (std::size_t i = 0, first = 0; i < calls.size(); ++i)
    {
        std::size_t end = first + 1;
        while (end < plan.size() && plan[end].end - plan[first].start <= 1800)
            ++end;
        const int64_t from = 3 * std::max (0, plan[first].start - o.melMargin),
                      to = std::min<int64_t> (4500 * 3, 3 * (plan[end - 1].end + o.melMargin));
        EXPECT_EQ (calls[i].first, mel[from][0].item<float>()) << "pass " << i << " starts a margin before its windows";
        EXPECT_EQ (calls[i].second, to - from) << "pass " << i;
        covered = plan[end - 1].end;
        first = end;
    }
    EXPECT_EQ (covered, 4500);
}
