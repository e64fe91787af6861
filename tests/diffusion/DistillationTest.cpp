// Progressive distillation: the teacher's schedules, the target that makes one step reach two, the loss, and a
// small student that learns to take its teacher's two steps in one.
#include "TestModels.h"
#include "diffusion/DiffusionModel.h"
#include "diffusion/Distillation.h"
#include "diffusion/Sampler.h"
#include "ictus/Error.h"

#include <gtest/gtest.h>

using namespace ictus;

TEST (Distillation, TheTeacherTakesEachStudentStepInTwoThroughItsMidpoint)
{
    const std::vector<int64_t> student { 999, 749, 499, 249 };
    EXPECT_EQ (teacherTimesteps (student), (std::vector<int64_t> { 999, 874, 749, 624, 499, 374, 249, 124 }));
    // no whole step between 1 and 0, nor between 0 and the end: each taken once
    EXPECT_EQ (teacherTimesteps ({ 2, 1, 0 }), (std::vector<int64_t> { 2, 1, 0 }));
    EXPECT_EQ (teacherTimesteps ({ 3 }), (std::vector<int64_t> { 3, 1 }));
    EXPECT_THROW (teacherTimesteps ({ 5, 7 }), Error);
}

TEST (Distillation, EachRoundsStudentIsEveryOtherStepOfItsTeacher)
{
    const auto last = respacedTimesteps (1000, 4, Spacing::trailing);
    const auto schedules = distillationSchedules (last, 4);
    ASSERT_EQ (schedules.size(), 5u);
    EXPECT_EQ (schedules.back(), last);
    EXPECT_EQ (schedules.front().size(), 64u);
    for (std::size_t r = 0; r + 1 < schedules.size(); ++r)
    {
        EXPECT_EQ (schedules[r].size(), 2 * schedules[r + 1].size());
        for (std::size_t i = 0; i < schedules[r + 1].size(); ++i)
            EXPECT_EQ (schedules[r][2 * i], schedules[r + 1][i]);
    }
}

TEST (Distillation, TheTargetX0MakesOneDdimStepLandOnTheTeachersResult)
{
    GaussianDiffusion d;
    torch::manual_seed (3);
    const auto xt = torch::randn ({ 3, 10, 26 }), target = torch::randn ({ 3, 10, 26 });
    const auto t = torch::tensor ({ int64_t (999), int64_t (500), int64_t (124) });
    const auto next = torch::tensor ({ int64_t (749), int64_t (250), int64_t (-1) });
    const auto x0 = x0Reaching (d, xt, t, next, target);
    EXPECT_TRUE (torch::allclose (ddimStepPerSample (d, xt, t, next, x0), target, 1e-4, 1e-4));
    EXPECT_TRUE (torch::allclose (x0[2], target[2])); // the last step's x0 is the result itself
    // the per-sample step is the sampler's DDIM step (eta 0)
    const auto one = d.ddimStep (xt.narrow (0, 1, 1), x0.narrow (0, 1, 1), 500, 250, 0.0, {});
    EXPECT_TRUE (torch::allclose (
        ddimStepPerSample (d, xt.narrow (0, 1, 1), t.narrow (0, 1, 1), next.narrow (0, 1, 1), x0.narrow (0, 1, 1)), one,
        1e-5, 1e-5));
}

namespace
{
struct Pair
{
    Denoiser teacher { nullptr }, student { nullptr };
};

Pair twins (uint64_t seed)
{
    Pair p { Denoiser (test::smallDenoiser (24, 1, 16)), Denoiser (test::smallDenoiser (24, 1, 16)) };
    test::randomizeParameters (*p.teacher, seed);
    torch::NoGradGuard noGrad;
    auto from = p.teacher->named_parameters();
    for (auto& q : p.student->named_parameters())
        q.value().copy_ (from[q.key()]);
    return p;
}
} // namespace

TEST (Distillation, AStudentEqualToATeacherThatTakesItsStepsOnceHasNothingToLearn)
{
    GaussianDiffusion d;
    auto p = twins (5);
    torch::manual_seed (1);
    const auto x0 = torch::randn ({ 2, 24, 26 }), features = torch::randn ({ 2, 24, 64 });
    // the teacher's schedule without midpoints: one step each, as the student's (the fused no-grad products of the
    // teacher and the student's with grad differ by rounding only)
    DistillationTeacher teacher { &p.teacher, 1.0, { 999, 500, 100 } };
    SampleDraws draws (std::vector<uint64_t> { 1, 2 });
    const auto terms = distillationStep (p.student, d, x0, features, { 999, 500, 100 }, teacher, draws);
    EXPECT_LT (terms.total.item<double>(), 1e-8);
    // with midpoints the teacher's two steps are not the student's one
    SampleDraws again (std::vector<uint64_t> { 1, 2 });
    teacher.timesteps = teacherTimesteps ({ 999, 499 });
    EXPECT_GT (distillationStep (p.student, d, x0, features, { 999, 499 }, teacher, again).total.item<double>(), 1e-6);
}

TEST (Distillation, AStudentLearnsToTakeInOneStepWhatItsGuidedTeacherTakesInTwo)
{
    GaussianDiffusion d;
    auto p = twins (7);
    torch::manual_seed (2);
    const auto x0 = torch::randn ({ 4, 24, 26 }) * 0.5, features = torch::randn ({ 4, 24, 64 });
    const std::vector<int64_t> student { 999, 499 };
    DistillationTeacher teacher { &p.teacher, 2.0, teacherTimesteps (student) };
    const std::vector<uint64_t> keys { 11, 12, 13, 14 };
    const auto loss = [&]
    {
        SampleDraws draws (keys);
        return distillationStep (p.student, d, x0, features, student, teacher, draws);
    };
    const double before = loss().mse.item<double>();
    torch::optim::Adam adam (p.student->parameters(), torch::optim::AdamOptions (3e-3));
    for (int i = 0; i < 150; ++i)
    {
        adam.zero_grad();
        loss().total.backward();
        adam.step();
    }
    const double after = loss().mse.item<double>();
    EXPECT_LT (after, 0.2 * before) << before << " -> " << after;
    for (const auto& q : p.teacher->parameters())
        EXPECT_FALSE (q.grad().defined()); // the teacher only teaches
}

namespace
{
/** One distillation loss of a fixed student, batch and draw against teachers guided in different ways. */
struct GuidedTeachers
{
    GaussianDiffusion d;
    Pair p = twins (9);
    torch::Tensor x0, features;
    const std::vector<int64_t> student { 999, 499 }; // the teacher's steps: 999, 749, 499, 249

    GuidedTeachers()
    {
        torch::manual_seed (4);
        x0 = torch::randn ({ 4, 24, 26 }) * 0.5, features = torch::randn ({ 4, 24, 64 });
    }

    double loss (double guidance, double low, double high, std::vector<int> alwaysGuided = {})
    {
        DistillationTeacher teacher { &p.teacher, guidance, teacherTimesteps (student),
                                      low,        high,     std::move (alwaysGuided) };
        SampleDraws draws (std::vector<uint64_t> { 21, 22, 23, 24 });
        return distillationStep (p.student, d, x0, features, student, teacher, draws).total.item<double>();
    }
};
} // namespace

TEST (Distillation, AGuidanceIntervalLeavesTheTeacherUnguidedAtTheStepsOutsideIt)
{
    GuidedTeachers t;
    const double unguided = t.loss (1.0, 0.0, 1.0), guided = t.loss (3.0, 0.0, 1.0);
    EXPECT_GT (std::abs (guided - unguided), 1e-6);
    EXPECT_NEAR (t.loss (3.0, 0.0, 0.2), unguided, 1e-9) << "no step's t / T in [0, 0.2]: guided nowhere";
    const double noisy = t.loss (3.0, 0.6, 1.0); // 999 and 749 guided, 499 and 249 not
    EXPECT_GT (std::abs (noisy - unguided), 1e-6);
    EXPECT_GT (std::abs (noisy - guided), 1e-6);
}

TEST (Distillation, AlwaysGuidedKeypointsTakeTheTeachersGuidanceAtStepsOutsideTheInterval)
{
    GuidedTeachers t;
    const double unguided = t.loss (1.0, 0.0, 1.0), guided = t.loss (3.0, 0.0, 1.0);
    ASSERT_NEAR (t.loss (3.0, 0.0, 0.2), unguided, 1e-9) << "no step in [0, 0.2]";
    const double arm = t.loss (3.0, 0.0, 0.2, { 7, 9 });
    EXPECT_GT (std::abs (arm - unguided), 1e-6) << "the arm's coordinates guided at every step";
    EXPECT_GT (std::abs (arm - guided), 1e-6) << "and only the arm's";
    EXPECT_NEAR (t.loss (3.0, 0.0, 1.0, { 7, 9 }), guided, 1e-9) << "every step guided anyway";
}

TEST (Distillation, ADistilledModelsScheduleIsReadBackAndABadOneIsRefused)
{
    DiffusionModelConfig c;
    c.distilled = DistilledSampling { { 999, 749, 499, 249 }, 2.0f, "default.ictus", "ab12" };
    const auto back = DiffusionModelConfig::fromJson (c.toJson());
    ASSERT_TRUE (back.distilled.has_value());
    EXPECT_EQ (back.distilled->timesteps, c.distilled->timesteps);
    EXPECT_EQ (back.distilled->guidance, 2.0f);
    EXPECT_EQ (back.distilled->teacher, "default.ictus");
    EXPECT_EQ (back.distilled->teacherSha256, "ab12");
    EXPECT_FALSE (DiffusionModelConfig::fromJson (DiffusionModelConfig().toJson()).distilled.has_value());
    EXPECT_FALSE (DiffusionModelConfig().toJson().contains ("distilled")); // other models' configs read as before
    EXPECT_FALSE (c.toJson()["distilled"].contains ("guidance_interval")) << "every step guided: written as before";
    c.distilled->guidanceLow = 0.0, c.distilled->guidanceHigh = 0.5;
    const auto interval = DiffusionModelConfig::fromJson (c.toJson());
    EXPECT_EQ (interval.distilled->guidanceLow, 0.0);
    EXPECT_EQ (interval.distilled->guidanceHigh, 0.5);
    EXPECT_FALSE (c.toJson()["distilled"].contains ("always_guided")) << "none: written as before";
    c.distilled->alwaysGuided = { 7, 9 };
    EXPECT_EQ (DiffusionModelConfig::fromJson (c.toJson()).distilled->alwaysGuided, (std::vector<int> { 7, 9 }));
    for (auto bad : { R"([13])", R"([-1])", R"([7.5])", R"(7)", R"(["left"])" })
    {
        auto j = c.toJson();
        j["distilled"]["always_guided"] = nlohmann::json::parse (bad);
        EXPECT_THROW (DiffusionModelConfig::fromJson (j), Error) << bad;
    }
    for (auto bad : { R"([0.6, 0.5])", R"([0, 2])", R"([0.5])", R"("half")" })
    {
        auto j = c.toJson();
        j["distilled"]["guidance_interval"] = nlohmann::json::parse (bad);
        EXPECT_THROW (DiffusionModelConfig::fromJson (j), Error) << bad;
    }
    for (auto bad : { R"([249, 499])", R"([1000])", R"([-1])", R"([])", R"([999.5])" })
    {
        auto j = c.toJson();
        j["distilled"]["timesteps"] = nlohmann::json::parse (bad);
        EXPECT_THROW (DiffusionModelConfig::fromJson (j), Error) << bad;
    }
    for (auto bad : { R"(1e300)", R"(-1)", R"("two")" })
    {
        auto j = c.toJson();
        j["distilled"]["guidance"] = nlohmann::json::parse (bad);
        EXPECT_THROW (DiffusionModelConfig::fromJson (j), Error) << bad;
    }
}

TEST (Distillation, TheSamplerTakesTheGivenTimestepsInsteadOfARespacedSchedule)
{
    Denoiser den (test::smallDenoiser (16));
    test::randomizeParameters (*den, 9);
    GaussianDiffusion d;
    const auto cond = den->encode (torch::randn ({ 1, 16, 64 }));
    SampleOptions o;
    o.timesteps = { 999, 600, 10 };
    EXPECT_EQ (o.schedule (1000), o.timesteps);
    std::vector<int> seen;
    auto gen = seededGenerator (1);
    ddimSample (den, d, cond, nullptr, torch::randn ({ 1, 16, 26 }), o, gen, {},
                [&] (int i, int n)
                {
                    seen.push_back (n);
                    return i >= 0;
                });
    EXPECT_EQ (seen, (std::vector<int> { 3, 3, 3 }));
    o.timesteps = { 10, 600 };
    EXPECT_THROW (o.validate (1000), Error);
}

TEST (Distillation, ASplitCopyHoldsTheOriginalsWeightsAndStartsWhereItsMusicEmbeddingIsZeroAsTheOriginal)
{
    DiffusionModelConfig config;
    config.denoiser = test::smallDenoiser (24, 2, 16);
    DiffusionModel original (config);
    test::randomizeParameters (*original->denoiser, 8);
    auto copy = splitStylizationCopy (original);
    EXPECT_TRUE (copy->config.denoiser.splitStylization);
    auto copied = copy->named_parameters();
    for (const auto& item : original->named_parameters())
        EXPECT_TRUE (torch::equal (copied[item.key()], item.value())) << item.key();
    const auto& block = copy->denoiser->layers[1]->ca_block->proj_out;
    EXPECT_TRUE (torch::equal (block->musicLinear->weight, block->embLinear->weight));
    EXPECT_EQ (block->musicLinear->bias.abs().max().item<float>(), 0.0f);
    EXPECT_THROW (splitStylizationCopy (copy), Error);
    // where the music embedding linear(proj(m)) is zero, silu(time + 0) = silu(time) + silu(0) exactly
    {
        torch::NoGradGuard noGrad;
        for (auto* m : { &original, &copy })
        {
            (*m)->denoiser->linear->weight.zero_();
            (*m)->denoiser->linear->bias.zero_();
        }
    }
    const auto x = torch::randn ({ 2, 24, 26 }), f = torch::randn ({ 2, 24, 64 });
    const auto t = torch::tensor ({ 20, 900 }, torch::kInt64);
    torch::NoGradGuard noGrad;
    const auto want = original->denoiser->forward (x, t, original->denoiser->encode (f));
    const auto got = copy->denoiser->forward (x, t, copy->denoiser->encode (f));
    const float scale = want.abs().max().item<float>();
    EXPECT_GT (scale, 1e-2f);
    EXPECT_LT ((want - got).abs().max().item<float>(), 1e-5f * scale);
}
