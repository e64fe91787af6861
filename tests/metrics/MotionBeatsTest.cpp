// Motion beats: summed joint speed and its strict minima, as scipy's argrelextrema finds them.
#include "metrics/MotionBeats.h"

#include "ictus/Error.h"

#include <gtest/gtest.h>

#include <cmath>

TEST (MotionBeats, SpeedIsTheSumOfJointSpeedsWithZeroFirstFrame)
{
    // 3 frames x 2 joints: joint 0 moves (3, 4) then (0, 0); joint 1 moves (0, 1) then (6, 8).
    const std::vector<float> xy { 0, 0, 1, 1, /**/ 3, 4, 1, 2, /**/ 3, 4, 7, 10 };
    const auto speed = ictus::motionSpeed (xy.data(), 3, 2);
    ASSERT_EQ (speed.size(), 3u);
    EXPECT_DOUBLE_EQ (speed[0], 0.0);
    EXPECT_DOUBLE_EQ (speed[1], 5.0 + 1.0);
    EXPECT_DOUBLE_EQ (speed[2], 0.0 + 10.0);
}

TEST (MotionBeats, StrictMinimaLikeArgrelextremaClip)
{
    // Order 2: index 2 is a strict minimum; the plateau 6-7 is not; endpoints never count (clip compares to itself).
    const std::vector<double> v { 3, 5, 1, 5, 6, 7, 2, 2, 9, 9, 3, 8, 4 };
    EXPECT_EQ (ictus::strictLocalMinima (v, 2), (std::vector<int> { 2, 10 }));
    // Near the start, clipped neighbours repeat v[0]: index 1 (value 1) is below v[0] = 4 and its right side.
    EXPECT_EQ (ictus::strictLocalMinima ({ 4, 1, 3, 5 }, 3), (std::vector<int> { 1 }));
    EXPECT_THROW (ictus::strictLocalMinima (v, 0), ictus::Error);
}

TEST (MotionBeats, SinusoidalSwingGivesMinimaAtTurningPoints)
{
    // One joint swinging x = sin(2 pi t / 1 s): speed minima at the turning points, every 0.5 s (15 frames). (With a
    // half-frame phase the two frames around each turning point tie, and strict minima find nothing, as scipy does.)
    const int frames = 300;
    std::vector<float> xy (std::size_t (frames) * 13 * 2, 0.5f);
    for (int t = 0; t < frames; ++t)
        xy[std::size_t (t) * 26 + 18] = float (0.5 + 0.1 * std::sin (2.0 * M_PI * t / 30.0));
    ictus::Motion motion { frames, xy };
    const auto beats = ictus::motionBeats (motion);
    // Turning points at frames 8 + 15 k (k = 0..19); frame 8 is not a strict minimum because speed[0] = 0 is within
    // 10 frames of it, so 19 beats remain, the last at 293.
    ASSERT_EQ (beats.frames.size(), 19u);
    EXPECT_EQ (beats.frames.front(), 23);
    EXPECT_EQ (beats.frames.back(), 293);
    for (std::size_t i = 1; i < beats.frames.size(); ++i)
        EXPECT_NEAR (beats.seconds[i] - beats.seconds[i - 1], 0.5, 1.0 / 30.0 + 1e-9);
    EXPECT_DOUBLE_EQ (beats.seconds[0], beats.frames[0] / 30.0);
}
