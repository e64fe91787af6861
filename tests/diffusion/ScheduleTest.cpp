#include "ictus/Error.h"
#include "diffusion/GaussianDiffusion.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ictus;

TEST (Schedule, LinearBetasAndFloat64CumulativeProduct)
{
    GaussianDiffusion d;
    ASSERT_EQ (d.steps(), 1000);
    EXPECT_DOUBLE_EQ (d.betas.front(), 1e-4);
    EXPECT_DOUBLE_EQ (d.betas.back(), 0.02);
    EXPECT_NEAR (d.betas[500], 1e-4 + (0.02 - 1e-4) * 500.0 / 999.0, 1e-17);
    long double ab = 1.0L;
    for (int i = 0; i <= 700; ++i)
        ab *= 1.0L - (1e-4L + (0.02L - 1e-4L) * i / 999.0L);
    EXPECT_NEAR (d.alphaBar (700), double (ab), 1e-14);
    EXPECT_DOUBLE_EQ (d.alphasCumprodPrev[0], 1.0);
}

TEST (Schedule, EvenlySpacedSchedulesFollowTheirDefinition)
{
    EXPECT_EQ (respacedTimesteps (1000, 1, Spacing::evenly), (std::vector<int64_t> { 999 }));
    EXPECT_EQ (respacedTimesteps (1000, 10, Spacing::evenly),
               (std::vector<int64_t> { 999, 888, 777, 666, 555, 444, 333, 222, 111, 0 }));
    auto s50 = respacedTimesteps (1000, 50, Spacing::evenly);
    ASSERT_EQ (s50.size(), 50u);
    for (int i = 0; i < 50; ++i)
        EXPECT_EQ (s50[size_t (49 - i)], std::llround (i * 999.0 / 49.0));
    auto s1000 = respacedTimesteps (1000, 1000, Spacing::evenly);
    for (int i = 0; i < 1000; ++i)
        EXPECT_EQ (s1000[size_t (i)], 999 - i);
}

TEST (Schedule, TrailingSchedulesStartAtTheLastStep)
{
    EXPECT_EQ (respacedTimesteps (1000, 1, Spacing::trailing), (std::vector<int64_t> { 999 }));
    EXPECT_EQ (respacedTimesteps (1000, 10, Spacing::trailing),
               (std::vector<int64_t> { 999, 899, 799, 699, 599, 499, 399, 299, 199, 99 }));
    auto s50 = respacedTimesteps (1000, 50, Spacing::trailing);
    for (int i = 0; i < 50; ++i)
        EXPECT_EQ (s50[size_t (i)], 999 - 20 * i);
    auto s1000 = respacedTimesteps (1000, 1000, Spacing::trailing);
    EXPECT_EQ (s1000.front(), 999);
    EXPECT_EQ (s1000.back(), 0);
}

TEST (Schedule, StepCountsOutsideOneToTAreRefused)
{
    EXPECT_THROW (respacedTimesteps (1000, 0, Spacing::evenly), Error);
    EXPECT_THROW (respacedTimesteps (1000, 1001, Spacing::trailing), Error);
}

TEST (Schedule, QSampleIsSqrtAlphaBarMix)
{
    GaussianDiffusion d;
    auto x0 = torch::full ({ 2, 3, 26 }, 0.5);
    auto noise = torch::full ({ 2, 3, 26 }, -1.0);
    auto xt = d.qSample (x0, torch::tensor ({ 0, 999 }, torch::kInt64), noise);
    for (int b = 0; b < 2; ++b)
    {
        const double ab = d.alphaBar (b == 0 ? 0 : 999);
        EXPECT_NEAR (xt[b][1][7].item<float>(), 0.5 * std::sqrt (ab) - std::sqrt (1 - ab), 1e-6);
    }
}

TEST (Schedule, DdimWithTheTrueX0FollowsQSampleOnEveryRespacedSchedule)
{
    // DDIM (eta 0) keeps the implied noise: with the true x0 each x_tau equals q_sample(x0, tau, noise).
    GaussianDiffusion d;
    torch::manual_seed (0);
    auto x0 = torch::randn ({ 1, 5, 26 }, torch::kFloat64);
    auto noise = torch::randn ({ 1, 5, 26 }, torch::kFloat64);
    for (int steps : { 1, 10, 50, 1000 })
        for (auto spacing : { Spacing::evenly, Spacing::trailing })
        {
            auto ts = respacedTimesteps (1000, steps, spacing);
            auto x = d.qSample (x0, torch::tensor ({ ts[0] }), noise);
            for (size_t i = 0; i < ts.size(); ++i)
            {
                const int64_t prev = i + 1 < ts.size() ? ts[i + 1] : -1;
                x = d.ddimStep (x, x0, ts[i], prev, 0.0, {});
                auto expected = prev < 0 ? x0 : d.qSample (x0, torch::tensor ({ prev }), noise);
                ASSERT_LT ((x - expected).abs().max().item<double>(), 1e-5) << steps << " steps, step " << i;
            }
        }
}

TEST (Schedule, EpsilonPredictionConvertsToX0)
{
    GaussianDiffusion d (1000, Prediction::epsilon);
    auto x0 = torch::randn ({ 2, 4, 26 });
    auto eps = torch::randn ({ 2, 4, 26 });
    auto t = torch::tensor ({ 20, 600 }, torch::kInt64);
    auto xt = d.qSample (x0, t, eps);
    EXPECT_LT ((d.predictX0 (eps, xt, t) - x0).abs().max().item<float>(), 1e-4f);
}
