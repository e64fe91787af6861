#include "ictus/Error.h"
#include "core/Npy.h"
#include "ictus/Presentation.h"
#include "data/Skeleton.h"
#include "data/Smoothing.h"
#include "TestSupport.h"

#include <cmath>
#include <sstream>

using namespace ictus;
using namespace ictus::smoothing;

namespace
{
std::vector<double> fixture (const std::string& name)
{
    return readNpy (test::repoPath ("tests/data/fixtures/" + name)).toDoubles();
}

double maxAbsDiff (const std::vector<double>& a, const std::vector<double>& b)
{
    EXPECT_EQ (a.size(), b.size());
    double d = 0;
    for (std::size_t i = 0; i < std::min (a.size(), b.size()); ++i)
        d = std::max (d, std::fabs (a[i] - b[i]));
    return d;
}
} // namespace

// Fixtures: scripts/fixtures/savgol_fixture.py (numpy lstsq / polyfit, following scipy's algorithm).
// Tolerance 1e-12 on coefficients and 1e-10 on filtered signals of magnitude ~1 (double arithmetic, measured ~1e-15).

TEST (Smoothing, CoefficientsMatchNumpyFixture)
{
    EXPECT_LT (maxAbsDiff (savgolCoefficients (19, 5), fixture ("savgol_coeffs_19_5.npy")), 1e-12);
    EXPECT_LT (maxAbsDiff (savgolCoefficients (11, 3), fixture ("savgol_coeffs_11_3.npy")), 1e-12);
}

TEST (Smoothing, CoefficientsMatchTheClassicalTable)
{
    // Savitzky & Golay (1964) tables: window 5 order 2 = [-3 12 17 12 -3] / 35; window 11 order 3 = [-36 .. 89 ..] /
    // 429.
    EXPECT_LT (maxAbsDiff (savgolCoefficients (5, 2), { -3 / 35.0, 12 / 35.0, 17 / 35.0, 12 / 35.0, -3 / 35.0 }),
               1e-14);
    const std::vector<double> t11 { -36, 9, 44, 69, 84, 89, 84, 69, 44, 9, -36 };
    std::vector<double> c11;
    for (double v : t11)
        c11.push_back (v / 429.0);
    EXPECT_LT (maxAbsDiff (savgolCoefficients (11, 3), c11), 1e-14);
}

TEST (Smoothing, FilterWithInterpEdgesMatchesNumpyFixture)
{
    for (int n : { 19, 40, 200 })
    {
        const auto in = fixture ("savgol_input_" + std::to_string (n) + ".npy");
        const auto diff =
            maxAbsDiff (savgolFilter (in, 19, 5), fixture ("savgol_output_" + std::to_string (n) + "_19_5.npy"));
        EXPECT_LT (diff, 1e-10) << "length " << n;
        std::ostringstream text;
        text << std::scientific << diff;
        RecordProperty ("max_diff_" + std::to_string (n), text.str());
    }
    EXPECT_LT (
        maxAbsDiff (savgolFilter (fixture ("savgol_input_40.npy"), 11, 3), fixture ("savgol_output_40_11_3.npy")),
        1e-10);
}

TEST (Smoothing, KeepsPolynomialsUpToItsOrderEverywhere)
{
    std::vector<double> x;
    for (int i = 0; i < 60; ++i)
    {
        const double t = i / 30.0;
        x.push_back (0.3 - t + 0.5 * t * t - 0.2 * std::pow (t, 5));
    }
    EXPECT_LT (maxAbsDiff (savgolFilter (x, 19, 5), x), 1e-9);
}

TEST (Smoothing, ShortSequencesUseTheLargestOddWindowThatFits)
{
    std::vector<double> x { 0.1, 0.9, -0.4, 0.3, 0.8, -0.7, 0.2, 0.5, -0.1, 0.6 };
    auto nine = savgolFilter (x, 9, 5);
    EXPECT_EQ (savgolFilter (x, 19, 5), nine);
    EXPECT_GT (maxAbsDiff (nine, x), 1e-3); // it does smooth
    std::vector<double> six (x.begin(), x.begin() + 6);
    EXPECT_EQ (savgolFilter (six, 19, 5), six); // window 5 <= polyorder 5: unchanged
}

TEST (Smoothing, MotionIsSmoothedPerJointAndAxis)
{
    Motion m { 50, std::vector<float> (50 * 26) };
    for (std::size_t i = 0; i < m.xy.size(); ++i)
        m.xy[i] = float (std::sin (0.37 * double (i)) + 0.01 * double (i % 26));
    const auto s = smoothMotion (m);
    for (int channel : { 0, 7, 25 })
    {
        std::vector<double> in;
        for (int f = 0; f < 50; ++f)
            in.push_back (m.xy[std::size_t (f * 26 + channel)]);
        const auto expected = savgolFilter (in, 19, 5);
        for (int f = 0; f < 50; ++f)
            ASSERT_NEAR (s.xy[std::size_t (f * 26 + channel)], expected[std::size_t (f)], 1e-6);
    }
}

TEST (Smoothing, PresentationSmoothsThenHoldsLimbsEachWhenAsked)
{
    Motion m { 50, std::vector<float> (50 * 26) };
    for (std::size_t i = 0; i < m.xy.size(); ++i)
        m.xy[i] = float (0.5 + 0.1 * std::sin (0.37 * double (i)) + 0.01 * double (i % 26));
    EXPECT_EQ (presentMotion (m, { false, false }).xy, m.xy);
    EXPECT_EQ (presentMotion (m, { true, false }).xy, smoothMotion (m).xy);
    EXPECT_EQ (presentMotion (m, { false, true }).xy, skeleton::keepLimbLengths (m).xy);
    EXPECT_EQ (presentMotion (m, Presentation {}).xy, skeleton::keepLimbLengths (smoothMotion (m)).xy)
        << "both by default";
}

TEST (Smoothing, RejectsBadWindowAndOrder)
{
    EXPECT_THROW (savgolCoefficients (18, 5), Error);
    EXPECT_THROW (savgolCoefficients (5, 5), Error);
    EXPECT_THROW (savgolFilter ({ 1.0, 2.0 }, 0, 0), Error);
    EXPECT_THROW (smoothMotion (Motion { 3, std::vector<float> (5) }), Error);
}
