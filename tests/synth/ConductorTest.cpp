#include "synth/Conductor.h"
#include "synth/Random.h"
#include "synth/Score.h"
#include "synth/Truth.h"

#include "data/Skeleton.h"
#include "metrics/BeatConsistency.h"
#include "beats/Beats.h"
#include "metrics/MotionBeats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <numeric>

using namespace ictus;
using namespace ictus::synth;

namespace
{

Motion conduct (uint64_t seed, bool noisy = true)
{
    return conductScore (composeScore (seed), drawConductorStyle (seed * 7 + 1), seed * 13 + 5, noisy);
}

/** Seconds-based BC of the motion's beats against the score's sounding beats (sigma 0.1 s). */
double beatScore (uint64_t seed)
{
    const Score score = composeScore (seed);
    const Motion m = conductScore (score, drawConductorStyle (seed * 7 + 1), seed * 13 + 5);
    return beatAlignment (trueBeats (score), motionBeats (m).seconds, 0.1).score;
}

/** ConductorMotion100's per-keypoint statistics (Chen et al. 2021, VirtualConductor): mean pose and, per keypoint
    group, the mean of its keypoints' standard deviations of x and y over the whole dataset (issue 27's table). */
constexpr double cm100Mean[13][2] { { 0.506, 0.409 }, { 0.527, 0.387 }, { 0.487, 0.385 }, { 0.554, 0.383 },
                                    { 0.452, 0.378 }, { 0.601, 0.479 }, { 0.399, 0.483 }, { 0.652, 0.596 },
                                    { 0.344, 0.612 }, { 0.625, 0.603 }, { 0.344, 0.632 }, { 0.563, 0.751 },
                                    { 0.437, 0.750 } };

struct Group
{
    const char* name;
    std::vector<int> joints;
    double std[2];
};

const std::vector<Group> cm100Groups {
    { "head", { 0, 1, 2, 3, 4 }, { 0.077, 0.058 } }, { "shoulders", { 5, 6 }, { 0.057, 0.034 } },
    { "elbows", { 7, 8 }, { 0.064, 0.062 } },        { "left wrist", { 9 }, { 0.111, 0.135 } },
    { "right wrist", { 10 }, { 0.098, 0.112 } },     { "hips", { 11, 12 }, { 0.042, 0.010 } }
};

/** Mean and standard deviation of one coordinate of one joint over frames of several motions. */
struct Moments
{
    double sum = 0, sumSq = 0, n = 0;
    void add (double v) { sum += v, sumSq += v * v, n += 1; }
    double mean() const { return sum / n; }
    double sd() const { return std::sqrt (std::max (0.0, sumSq / n - mean() * mean())); }
};

/** The pooled and the mean within-clip standard deviation of a group's coordinate (the mean over its keypoints). */
std::pair<double, double> groupSpread (const std::vector<Motion>& motions, const Group& g, int c)
{
    double pooled = 0, within = 0;
    for (int j : g.joints)
    {
        Moments all;
        for (const Motion& m : motions)
        {
            Moments one;
            for (int f = 0; f < m.frames; ++f)
            {
                const double v = c == 0 ? m.x (f, j) : m.y (f, j);
                all.add (v), one.add (v);
            }
            within += one.sd() / double (motions.size() * g.joints.size());
        }
        pooled += all.sd() / double (g.joints.size());
    }
    return { pooled, within };
}

/** Two hours of the generator's conductors, one 60 s clip per dataset seed as synth-data draws them. */
const std::vector<Motion>& twoHours()
{
    static const std::vector<Motion> motions = []
    {
        std::vector<Motion> out;
        for (uint64_t clip = 0; clip < 120; ++clip)
            out.push_back (conductScore (composeScore (mixSeed (clip + 1)), drawConductorStyle (mixSeed (clip + 3)),
                                         mixSeed (clip + 4)));
        return out;
    }();
    return motions;
}

} // namespace

TEST (SynthConductor, SpreadOfEveryKeypointGroupMatchesConductorMotion100)
{
    // Issue 27: each group's pooled standard deviation in x and y within 0.8-1.25 times ConductorMotion100's (the
    // elbows too, since their bend foreshortens as a filmed arm's: Body.cpp's poseArm)
    for (const Group& g : cm100Groups)
        for (int c : { 0, 1 })
        {
            const auto [pooled, within] = groupSpread (twoHours(), g, c);
            std::printf ("%-12s %c: pooled %.4f (CM100 %.3f, ratio %.2f), within a clip %.4f\n", g.name, "xy"[c],
                         pooled, g.std[c], pooled / g.std[c], within);
            EXPECT_GT (pooled, 0.8 * g.std[c]) << g.name << " "
                                               << "xy"[c];
            EXPECT_LT (pooled, 1.25 * g.std[c]) << g.name << " "
                                                << "xy"[c];
        }
}

TEST (SynthConductor, NothingIsRigidWithinAClip)
{
    // Within a clip (each clip's own spread, averaged over clips), head, shoulders and hips move by at least 0.4 of
    // ConductorMotion100's pooled spread (issue 27's bar for the model, which the data must carry), the beat hand's
    // vertical stroke by at least 0.075.
    for (const Group& g : cm100Groups)
        for (int c : { 0, 1 })
        {
            const bool body = g.name == std::string ("head") || g.name == std::string ("shoulders")
                              || (g.name == std::string ("hips") && c == 0);
            if (body)
            {
                EXPECT_GT (groupSpread (twoHours(), g, c).second, 0.4 * g.std[c]) << g.name << " "
                                                                                  << "xy"[c];
            }
        }
    EXPECT_GT (groupSpread (twoHours(), cm100Groups[4], 1).second, 0.075) << "the beat hand's vertical stroke";
}

TEST (SynthConductor, MeanPoseIsConductorMotion100s)
{
    for (int j = 0; j < 13; ++j)
    {
        Moments x, y;
        for (const Motion& m : twoHours())
            for (int f = 0; f < m.frames; ++f)
                x.add (m.x (f, j)), y.add (m.y (f, j));
        std::printf ("joint %2d mean (%.3f, %.3f), CM100 (%.3f, %.3f)\n", j, x.mean(), y.mean(), cm100Mean[j][0],
                     cm100Mean[j][1]);
        EXPECT_LT (std::hypot (x.mean() - cm100Mean[j][0], y.mean() - cm100Mean[j][1]), 0.025)
            << skeleton::jointNames[std::size_t (j)];
    }
}

TEST (SynthConductor, MotionBeatsFallOnTrueBeats)
{
    // The generator's ceiling: about 0.81 over 200 clips (docs/synth/README.md); beats shifted by half a beat score far
    // lower.
    std::vector<double> scores;
    for (uint64_t seed = 0; seed < 40; ++seed)
        scores.push_back (beatScore (seed));
    const double mean = std::accumulate (scores.begin(), scores.end(), 0.0) / double (scores.size());
    EXPECT_GT (mean, 0.7);
}

TEST (SynthConductor, ShiftedBeatsScoreLower)
{
    // Control for the test above: the same motion against beats moved by half a beat must score clearly lower.
    double aligned = 0, shifted = 0;
    for (uint64_t seed = 0; seed < 20; ++seed)
    {
        const Score score = composeScore (seed);
        const Motion m = conductScore (score, drawConductorStyle (seed * 7 + 1), seed * 13 + 5);
        std::vector<double> beats = trueBeats (score), moved;
        for (std::size_t i = 0; i + 1 < beats.size(); ++i)
            moved.push_back (0.5 * (beats[i] + beats[i + 1]));
        const auto motion = motionBeats (m).seconds;
        aligned += beatAlignment (beats, motion, 0.1).score;
        shifted += beatAlignment (moved, motion, 0.1).score;
    }
    EXPECT_GT (aligned, shifted * 1.5);
}

TEST (SynthConductor, BoneLengthsStayWithinAFewPercent)
{
    std::vector<double> all;
    for (uint64_t seed = 0; seed < 10; ++seed)
        for (bool noisy : { false, true })
        {
            const Motion m = conduct (seed, noisy);
            const std::vector<float> lengths = skeleton::boneLengths (m);
            const int limbs = int (skeleton::drawnLimbs.size());
            for (int l = 0; l < limbs; ++l)
            {
                std::vector<double> v;
                for (int f = 0; f < m.frames; ++f)
                    v.push_back (lengths[std::size_t (f * limbs + l)]);
                const double mean = std::accumulate (v.begin(), v.end(), 0.0) / double (v.size());
                std::vector<double> dev;
                for (double x : v)
                    dev.push_back (std::abs (x / mean - 1));
                std::sort (dev.begin(), dev.end());
                if (noisy)
                    all.insert (all.end(), dev.begin(), dev.end());
                const auto [a, b] = skeleton::drawnLimbs[std::size_t (l)];
                // a turning head foreshortens the face's bones, a bent arm seen at an angle its bones (Body.cpp's
                // poseArm) and a rising shoulder the torso's, as in a real video; the shoulder line and the hips only
                // the camera's shear
                const bool face = a <= 4, torso = (a == 5 || a == 6) && b >= 11, arm = b >= 7 && b <= 10;
                if (! noisy)
                    EXPECT_LT (dev.back(), face    ? 0.15
                                           : arm   ? 0.4
                                           : torso ? 0.08
                                                   : 0.05)
                        << "clean limb " << l << " seed " << seed;
                else // jitter moves short head bones by more; 90% of frames within 10% for every limb but the arms
                     // (30%)
                    EXPECT_LT (dev[dev.size() * 9 / 10], arm ? 0.3 : 0.10) << "noisy limb " << l << " seed " << seed;
            }
        }
    std::sort (all.begin(), all.end());
    EXPECT_LT (all[all.size() / 2], 0.01) << "median change of a bone's length";
}

TEST (SynthConductor, EveryValueInsideTheFrame)
{
    // the camera keeps every clip's clean motion 0.02 inside the picture (zooming out where a hand would leave it)
    for (uint64_t seed = 0; seed < 60; ++seed)
    {
        const Motion m = conduct (seed, false);
        ASSERT_EQ (m.frames, 1800);
        const auto [lo, hi] = std::minmax_element (m.xy.begin(), m.xy.end());
        EXPECT_GE (*lo, 0.0199f) << "seed " << seed;
        EXPECT_LE (*hi, 0.9801f) << "seed " << seed;
        for (float v : conduct (seed).xy)
            ASSERT_TRUE (v >= 0.0f && v <= 1.0f) << "seed " << seed;
    }
}

TEST (SynthConductor, NormalizedLikeConductorMotion100ThenFramedByItsCamera)
{
    ConductorStyle style = drawConductorStyle (3 * 7 + 1);
    style.framing = {};
    const Motion m = conductScore (composeScore (3), style, 3 * 13 + 5, false);
    const auto hipsAndShoulders = [] (const Motion& m)
    {
        double shoulders = 0, hipX = 0, hipY = 0;
        for (int f = 0; f < m.frames; ++f)
        {
            shoulders += m.x (f, skeleton::leftShoulder) - m.x (f, skeleton::rightShoulder);
            hipX += 0.5 * (m.x (f, skeleton::leftHip) + m.x (f, skeleton::rightHip));
            hipY += 0.5 * (m.y (f, skeleton::leftHip) + m.y (f, skeleton::rightHip));
        }
        return std::array<double, 3> { shoulders / m.frames, hipX / m.frames, hipY / m.frames };
    };
    const auto normalized = hipsAndShoulders (m);
    EXPECT_NEAR (normalized[0], 0.2, 1e-4);
    EXPECT_NEAR (normalized[1], 0.5, 1e-4);
    EXPECT_NEAR (normalized[2], 0.75, 1e-4);
    // each clip's camera: the hips are not pinned and the scale differs between clips
    double hipX = 0, hipXSq = 0, width = 0, widthSq = 0;
    for (uint64_t seed = 0; seed < 20; ++seed)
    {
        const auto framed = hipsAndShoulders (conduct (seed, false));
        hipX += framed[1], hipXSq += framed[1] * framed[1], width += framed[0], widthSq += framed[0] * framed[0];
    }
    EXPECT_GT (std::sqrt (hipXSq / 20 - (hipX / 20) * (hipX / 20)), 0.01) << "hip centre between clips";
    EXPECT_GT (std::sqrt (widthSq / 20 - (width / 20) * (width / 20)), 0.005) << "shoulder width between clips";
    EXPECT_NEAR (width / 20, 0.2, 0.02);
}

TEST (SynthConductor, FacesTheCameraRightHandBeatsAtSmallerX)
{
    for (uint64_t seed = 0; seed < 10; ++seed)
    {
        const Motion m = conduct (seed, false);
        double right = 0, left = 0, noseY = 0, shoulderY = 0, rightTravel = 0;
        for (int f = 0; f < m.frames; ++f)
        {
            right += m.x (f, skeleton::rightWrist);
            left += m.x (f, skeleton::leftWrist);
            noseY += m.y (f, skeleton::nose);
            shoulderY += m.y (f, skeleton::rightShoulder);
            if (f > 0)
                rightTravel += std::abs (m.y (f, skeleton::rightWrist) - m.y (f - 1, skeleton::rightWrist));
        }
        EXPECT_LT (right, left) << "seed " << seed;
        EXPECT_LT (noseY, shoulderY) << "head above the shoulders (y down), seed " << seed;
        EXPECT_GT (rightTravel, 1.0) << "the right hand beats, seed " << seed;
    }
}

TEST (SynthConductor, SameSeedSameMotion)
{
    const Motion a = conduct (11), b = conduct (11), c = conduct (12);
    EXPECT_EQ (a.xy, b.xy);
    EXPECT_NE (a.xy, c.xy);
}
