#include "synth/Conductor.h"
#include "synth/Score.h"
#include "synth/Truth.h"

#include "data/Skeleton.h"
#include "metrics/BeatConsistency.h"
#include "metrics/Beats.h"

#include <gtest/gtest.h>

#include <algorithm>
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

} // namespace

TEST (SynthConductor, MotionBeatsFallOnTrueBeats)
{
    // The generator's ceiling: about 0.81 over 200 clips (docs/synth/README.md); beats shifted by half a beat score far lower.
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
                if (! noisy)
                    EXPECT_LT (dev.back(), 0.03) << "clean limb " << l << " seed " << seed;
                else // jitter moves short head bones by more; 90% of frames within 10% for every limb
                    EXPECT_LT (dev[dev.size() * 9 / 10], 0.10) << "noisy limb " << l << " seed " << seed;
            }
        }
}

TEST (SynthConductor, EveryValueInsideTheFrame)
{
    for (uint64_t seed = 0; seed < 30; ++seed)
    {
        const Motion m = conduct (seed);
        ASSERT_EQ (m.frames, 1800);
        for (float v : m.xy)
            ASSERT_TRUE (v >= 0.0f && v <= 1.0f) << "seed " << seed;
    }
}

TEST (SynthConductor, NormalizedLikeConductorMotion100)
{
    const Motion m = conduct (3, false);
    double shoulders = 0, hipX = 0, hipY = 0;
    for (int f = 0; f < m.frames; ++f)
    {
        shoulders += m.x (f, skeleton::leftShoulder) - m.x (f, skeleton::rightShoulder);
        hipX += 0.5 * (m.x (f, skeleton::leftHip) + m.x (f, skeleton::rightHip));
        hipY += 0.5 * (m.y (f, skeleton::leftHip) + m.y (f, skeleton::rightHip));
    }
    EXPECT_NEAR (shoulders / m.frames, 0.2, 1e-4);
    EXPECT_NEAR (hipX / m.frames, 0.5, 1e-4);
    EXPECT_NEAR (hipY / m.frames, 0.75, 1e-4);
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
