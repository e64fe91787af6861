// Beat Consistency: paper protocol (90 Hz vs 30 Hz indices unconverted, sigma 3) and corrected (seconds, both ways).
#include "metrics/BeatConsistency.h"

#include "ictus/Error.h"

#include <gtest/gtest.h>

#include <cmath>

TEST (BeatConsistencyPaper, ComparesNinetyHertzAgainstThirtyHertzIndicesUnconverted)
{
    // Music beats at 1, 2, 3 s are 90 Hz frames 90, 180, 270; motion beats at the same instants are 30 Hz frames
    // 30, 60, 90. Unconverted, only music frame 90 finds motion frame 90 (d = 0); 180 and 270 are 90 and 180 away.
    const auto bc = ictus::beatConsistencyPaper ({ 90, 180, 270 }, { 30, 60, 90 });
    ASSERT_TRUE (bc.defined);
    const double expected = (1.0 + std::exp (-90.0 * 90.0 / 18.0) + std::exp (-180.0 * 180.0 / 18.0)) / 3.0;
    EXPECT_NEAR (bc.score, expected, 1e-15);
    EXPECT_EQ (bc.sourceBeats, 3u);
    EXPECT_EQ (bc.targetBeats, 3u);
}

TEST (BeatConsistencyPaper, SigmaThreeFramesByHand)
{
    // d = |12 - 10| = 2 and |3 - 10| = 7 -> mean of exp(-4/18) and exp(-49/18).
    const auto bc = ictus::beatConsistencyPaper ({ 3, 12 }, { 10, 40 });
    EXPECT_NEAR (bc.score, 0.5 * (std::exp (-4.0 / 18.0) + std::exp (-49.0 / 18.0)), 1e-15);
}

TEST (BeatConsistencyPaper, NoMotionBeatsScoresZeroAndNoMusicBeatsIsUndefined)
{
    const auto noMotion = ictus::beatConsistencyPaper ({ 10, 20 }, {});
    EXPECT_TRUE (noMotion.defined);
    EXPECT_EQ (noMotion.score, 0.0);
    const auto noMusic = ictus::beatConsistencyPaper ({}, { 10, 20 });
    EXPECT_FALSE (noMusic.defined);
    EXPECT_TRUE (std::isnan (noMusic.score));
}

TEST (BeatConsistencyCorrected, SameInstantsInSecondsAlignPerfectlyBothWays)
{
    const auto bc =
        ictus::beatConsistencyCorrected ({ 90 / 90.0, 180 / 90.0, 270 / 90.0 }, { 30 / 30.0, 60 / 30.0, 90 / 30.0 });
    EXPECT_NEAR (bc.musicToMotion.score, 1.0, 1e-15);
    EXPECT_NEAR (bc.motionToMusic.score, 1.0, 1e-15);
}

TEST (BeatConsistencyCorrected, DirectionsDifferWhenMotionHasExtraBeats)
{
    // Music at 1 s and 2 s; motion at 1.1 s, 2 s and 3 s. sigma = 0.1 s.
    const auto bc = ictus::beatConsistencyCorrected ({ 1.0, 2.0 }, { 1.1, 2.0, 3.0 });
    const double near = std::exp (-0.01 / 0.02); // d = 0.1 s = sigma
    EXPECT_NEAR (bc.musicToMotion.score, (near + 1.0) / 2.0, 1e-12);
    EXPECT_NEAR (bc.motionToMusic.score, (near + 1.0 + std::exp (-1.0 / 0.02)) / 3.0, 1e-12);
    EXPECT_EQ (bc.motionToMusic.sourceBeats, 3u);
}

TEST (BeatConsistencyCorrected, SigmaIsThreeMotionFrames)
{
    // One motion frame late (1/30 s): exp(-(1/30)^2 / (2 * 0.1^2)) = exp(-1/18), the paper's sigma of 3 frames.
    const auto bc = ictus::beatConsistencyCorrected ({ 1.0 }, { 1.0 + 1.0 / 30.0 });
    EXPECT_NEAR (bc.musicToMotion.score, std::exp (-1.0 / 18.0), 1e-12);
}

TEST (BeatConsistency, MeanLeavesUndefinedClipsOut)
{
    const auto mean =
        ictus::meanBeatScore ({ ictus::beatConsistencyPaper ({ 10 }, { 10 }), ictus::beatConsistencyPaper ({}, { 10 }),
                                ictus::beatConsistencyPaper ({ 10 }, {}) });
    EXPECT_DOUBLE_EQ (mean.mean, 0.5);
    EXPECT_EQ (mean.defined, 2u);
    EXPECT_EQ (mean.skipped, 1u);
    EXPECT_TRUE (std::isnan (ictus::meanBeatScore ({}).mean));
}

TEST (BeatConsistency, NonPositiveSigmaIsAnError)
{
    EXPECT_THROW (ictus::beatAlignment ({ 1.0 }, { 1.0 }, 0.0), ictus::Error);
}
