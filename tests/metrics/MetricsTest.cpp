// MSE, SE, latent MSE, FGD and Diversity in both protocols, against hand-computed values.
#include "metrics/Metrics.h"

#include "ictus/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace
{

/** A float64 tensor of the given shape from values. */
torch::Tensor tensor (std::vector<double> values, std::vector<int64_t> shape)
{
    return torch::tensor (values, torch::kFloat64).reshape (shape);
}

/** Real channel rows (2 clips x (2 rows, 2 dims)): (1,0), (-1,0) | (0,1), (0,-1): mean 0, cov ddof 1 = 2/3 I. */
ictus::ClipTensors realRows()
{
    return { tensor ({ 1, 0, -1, 0 }, { 2, 2 }), tensor ({ 0, 1, 0, -1 }, { 2, 2 }) };
}

/** The same rows as 2 x + 1: mean (1, 1), cov 8/3 I. */
ictus::ClipTensors generatedRows()
{
    ictus::ClipTensors out;
    for (const auto& clip : realRows())
        out.push_back (2.0 * clip + 1.0);
    return out;
}

} // namespace

TEST (Reconstruction, MseIsTheMeanOfPerClipMeans)
{
    const auto zero = torch::zeros ({ 2, 1, 2 }, torch::kFloat64);
    const ictus::ClipTensors truth { zero, zero };
    const ictus::ClipTensors predicted { tensor ({ 1, -1, 1, 1 }, { 2, 1, 2 }), tensor ({ 3, 0, 0, 0 }, { 2, 1, 2 }) };
    EXPECT_DOUBLE_EQ (ictus::motionMse (predicted, truth), (1.0 + 9.0 / 4.0) / 2.0);
}

TEST (Reconstruction, SeIsL1AndLatentMseIsSquared)
{
    const auto zero = torch::zeros ({ 1, 2 }, torch::kFloat64);
    const ictus::ClipTensors truth { zero, zero };
    const ictus::ClipTensors predicted { tensor ({ 1, -1 }, { 1, 2 }), tensor ({ 2, 0 }, { 1, 2 }) };
    EXPECT_DOUBLE_EQ (ictus::featureL1 (predicted, truth), (1.0 + 1.0) / 2.0);
    EXPECT_DOUBLE_EQ (ictus::featureMse (predicted, truth), (1.0 + 2.0) / 2.0);
}

TEST (Reconstruction, JitterIsTheMeanAbsoluteSecondDifferencePerClip)
{
    // clip 1: x = 0, 1, 4, 9 (second differences 2, 2), y constant: mean 1; clip 2: a straight line: 0; clip 3: too
    // short: 0
    const ictus::ClipTensors clips { tensor ({ 0, 5, 1, 5, 4, 5, 9, 5 }, { 4, 1, 2 }),
                                     tensor ({ 0, 1, 2, 3, 4, 5 }, { 3, 1, 2 }),
                                     torch::zeros ({ 2, 1, 2 }, torch::kFloat64) };
    EXPECT_DOUBLE_EQ (ictus::motionJitter (clips), (1.0 + 0.0 + 0.0) / 3.0);
    EXPECT_THROW (ictus::motionJitter ({}), ictus::Error);
}

TEST (Reconstruction, MismatchedClipsAreClearErrors)
{
    const ictus::ClipTensors one { torch::zeros ({ 3 }) }, two { torch::zeros ({ 3 }), torch::zeros ({ 3 }) };
    EXPECT_THROW (ictus::motionMse (one, two), ictus::Error);
    EXPECT_THROW (ictus::motionMse ({ torch::zeros ({ 3 }) }, { torch::zeros ({ 4 }) }), ictus::Error);
    EXPECT_THROW (ictus::motionMse ({}, {}), ictus::Error);
}

TEST (Frechet, GaussianUsesDdofOne)
{
    const auto g = ictus::fitGaussian (ictus::stackRows (realRows()));
    EXPECT_TRUE (torch::allclose (g.mean, torch::zeros ({ 2 }, torch::kFloat64)));
    EXPECT_TRUE (torch::allclose (g.covariance, torch::eye (2, torch::kFloat64) * (2.0 / 3.0), 0.0, 1e-15));
}

TEST (Frechet, GaussianMatchesTheDefinitionOnARandomTallMatrix)
{
    // The covariance goes through BLAS dsyrk: check it against sum_i (x_i - mu)(x_i - mu)^T / (N - 1) written out.
    torch::manual_seed (3);
    const auto x = torch::randn ({ 50, 7 }, torch::kFloat64) * torch::arange (1, 8, torch::kFloat64) + 2.0;
    const auto g = ictus::fitGaussian (x);
    auto expected = torch::zeros ({ 7, 7 }, torch::kFloat64);
    const auto mu = x.mean (0);
    for (int64_t i = 0; i < 50; ++i)
        expected += torch::outer (x[i] - mu, x[i] - mu);
    expected /= 49.0;
    EXPECT_TRUE (torch::allclose (g.covariance, expected, 1e-12, 1e-12));
    EXPECT_TRUE (torch::equal (g.covariance, g.covariance.t()));
}

TEST (FgdPaper, TwoClipsOfChannelRowsByHand)
{
    // |mu|^2 = 2; tr S_r = 4/3; tr S_g = 16/3; tr sqrt(S_r S_g) = tr sqrt(16/9 I) = 8/3 -> 2 + 20/3 - 16/3 = 10/3.
    const auto fgd = ictus::fgdPaper (realRows(), generatedRows());
    EXPECT_NEAR (fgd.distance, 10.0 / 3.0, 1e-12);
    EXPECT_FALSE (fgd.retried);
    EXPECT_FALSE (fgd.fellBack);
    EXPECT_NEAR (ictus::fgdPaper (generatedRows(), realRows()).distance, 10.0 / 3.0, 1e-12);
    EXPECT_NEAR (ictus::fgdPaper (realRows(), realRows()).distance, 0.0, 1e-12);
}

TEST (Frechet, NonCommutingCovariancesMatchTheTwoByTwoClosedForm)
{
    // For 2 x 2 M with positive eigenvalues, tr sqrt(M) = sqrt(tr M + 2 sqrt(det M)).
    const auto s1 = tensor ({ 2, 1, 1, 2 }, { 2, 2 }), s2 = tensor ({ 1, 0, 0, 4 }, { 2, 2 });
    const auto mu1 = tensor ({ 0, 1 }, { 2 }), mu2 = tensor ({ 1, 3 }, { 2 });
    const double trSqrt = std::sqrt (10.0 + 2.0 * std::sqrt (3.0 * 4.0)); // tr(S1 S2) = 10, det = 3 * 4
    const auto fd = ictus::frechetDistance ({ mu1, s1 }, { mu2, s2 });
    EXPECT_NEAR (fd.distance, 5.0 + 4.0 + 5.0 - 2.0 * trSqrt, 1e-12);
}

TEST (Frechet, ImaginaryRootAboveToleranceFallsBackToTenToTheTen)
{
    const auto mu = torch::zeros ({ 2 }, torch::kFloat64);
    const auto fd =
        ictus::frechetDistance ({ mu, torch::eye (2, torch::kFloat64) }, { mu, -torch::eye (2, torch::kFloat64) });
    EXPECT_TRUE (fd.fellBack);
    EXPECT_EQ (fd.distance, 1e10);
    EXPECT_NEAR (fd.maxImaginary, 1.0, 1e-12);
}

TEST (Frechet, TinyNegativeEigenvaluesKeepTheRealPart)
{
    // A rank-1 covariance (64 rows for many dims in the GAN protocol are like this): no fallback.
    const auto v = tensor ({ 1, 2, 3 }, { 3, 1 });
    const auto s = torch::mm (v, v.t());
    const auto mu = torch::zeros ({ 3 }, torch::kFloat64);
    const auto fd = ictus::frechetDistance ({ mu, s }, { mu, s });
    EXPECT_FALSE (fd.fellBack);
    EXPECT_NEAR (fd.distance, 0.0, 1e-6);
}

TEST (Frechet, ShapeMismatchIsAClearError)
{
    const auto g2 = ictus::Gaussian { torch::zeros ({ 2 }, torch::kFloat64), torch::eye (2, torch::kFloat64) };
    const auto g3 = ictus::Gaussian { torch::zeros ({ 3 }, torch::kFloat64), torch::eye (3, torch::kFloat64) };
    EXPECT_THROW (ictus::frechetDistance (g2, g3), ictus::Error);
    EXPECT_THROW (ictus::fitGaussian (torch::zeros ({ 1, 3 })), ictus::Error);
    EXPECT_THROW (ictus::fgdPaper ({ torch::zeros ({ 2, 3 }) }, { torch::zeros ({ 2, 4 }) }), ictus::Error);
}

TEST (FgdCorrected, TimeMeanPoolingGivesOneSamplePerClip)
{
    // Four (C = 2, T = 2) clips whose time means are (1,0), (-1,0), (0,1), (0,-1); generated = 2 x + 1.
    ictus::ClipTensors real, generated;
    for (const auto& m : std::vector<std::pair<double, double>> { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 } })
    {
        const auto clip = tensor ({ m.first + 0.5, m.first - 0.5, m.second + 0.25, m.second - 0.25 }, { 2, 2 });
        real.push_back (clip);
        generated.push_back (2.0 * clip + 1.0);
    }
    const auto samples = ictus::clipSamples (real, ictus::ClipPooling::timeMean);
    ASSERT_EQ (samples.sizes(), (torch::IntArrayRef { 4, 2 }));
    EXPECT_NEAR (ictus::fgdCorrected (real, generated).distance, 10.0 / 3.0, 1e-12);
}

TEST (FgdCorrected, FramePoolingTakesEveryFrameAsASample)
{
    // Channel-first (2, 2) clips: the frames (columns) are the samples (1,0), (-1,0) | (0,1), (0,-1).
    const ictus::ClipTensors real { tensor ({ 1, -1, 0, 0 }, { 2, 2 }), tensor ({ 0, 0, 1, -1 }, { 2, 2 }) };
    ictus::ClipTensors generated;
    for (const auto& clip : real)
        generated.push_back (2.0 * clip + 1.0);
    EXPECT_NEAR (ictus::fgdCorrected (real, generated, ictus::ClipPooling::frames).distance, 10.0 / 3.0, 1e-12);
}

TEST (FeatureDistance, PairsRowsAndSumsOverTime)
{
    // Rows: |(1,0)-(3,1)| = 3, |(-1,0)-(-1,1)| = 1, |(0,1)-(1,3)| = 3, |(0,-1)-(1,-1)| = 1 -> mean 2.
    EXPECT_DOUBLE_EQ (ictus::featureDistancePaper (realRows(), generatedRows()), 2.0);
}

TEST (DiversityPaper, KnownPermutationWithAFixedPoint)
{
    // Clips of (2 rows, 2 dims). perm = [0, 2, 1]: clip 0 meets itself (0), clips 1 and 2 meet each other.
    const ictus::ClipTensors clips { tensor ({ 0, 0, 0, 0 }, { 2, 2 }), tensor ({ 1, 2, 3, 4 }, { 2, 2 }),
                                     tensor ({ 0, 0, 5, 5 }, { 2, 2 }) };
    // clip1 vs clip2: rows |1-0|+|2-0| = 3 and |3-5|+|4-5| = 3 -> row mean 3.
    EXPECT_DOUBLE_EQ (ictus::diversityPaper (clips, { 0, 2, 1 }), (0.0 + 3.0 + 3.0) / 3.0);
    // maxClips = 2 uses the first two clips and the first two entries: (0 + 3) / 2.
    EXPECT_DOUBLE_EQ (ictus::diversityPaper (clips, { 0, 2, 1 }, 2), 1.5);
    EXPECT_THROW (ictus::diversityPaper (clips, std::vector<int64_t> { 0, 1 }), ictus::Error);
    EXPECT_THROW (ictus::diversityPaper (clips, std::vector<int64_t> { 0, 1, 7 }), ictus::Error);
}

TEST (DiversityPaper, SeededPermutationIsAPermutationAndRepeatable)
{
    const auto a = ictus::randomPermutation (294, 7), b = ictus::randomPermutation (294, 7);
    EXPECT_EQ (a, b);
    EXPECT_EQ (std::set<int64_t> (a.begin(), a.end()).size(), 294u);
    EXPECT_NE (a, ictus::randomPermutation (294, 8));
}

TEST (DiversityCorrected, GivenPairsByHandAndSelfPairsRejected)
{
    const ictus::ClipTensors clips { tensor ({ 0, 0 }, { 1, 2 }), tensor ({ 1, 2 }, { 1, 2 }),
                                     tensor ({ 4, 4 }, { 1, 2 }) };
    // (0,1): 3; (1,2): 3 + 2 = 5; (2,0): 8 -> mean 16 / 3.
    EXPECT_DOUBLE_EQ (ictus::diversityOfPairs (clips, { { 0, 1 }, { 1, 2 }, { 2, 0 } }), 16.0 / 3.0);
    EXPECT_THROW (ictus::diversityOfPairs (clips, { { 1, 1 } }), ictus::Error);
    EXPECT_THROW (ictus::diversityCorrected ({ clips[0] }, 1), ictus::Error);
}

TEST (DiversityCorrected, RandomPairsNeverSelfCoverAllOrderedPairsAndAreSeeded)
{
    const auto pairs = ictus::randomDistinctPairs (4, 6000, 42);
    std::set<std::pair<int64_t, int64_t>> seen;
    for (const auto& p : pairs)
    {
        ASSERT_NE (p.first, p.second);
        seen.insert (p);
    }
    EXPECT_EQ (seen.size(), 12u); // 4 x 3 ordered pairs
    EXPECT_EQ (pairs, ictus::randomDistinctPairs (4, 6000, 42));
    // Two clips: every pair is (0, 1) or (1, 0), so the diversity is exactly their distance.
    const ictus::ClipTensors two { tensor ({ 0, 0 }, { 1, 2 }), tensor ({ 1, 2 }, { 1, 2 }) };
    EXPECT_DOUBLE_EQ (ictus::diversityCorrected (two, 3), 3.0);
}
