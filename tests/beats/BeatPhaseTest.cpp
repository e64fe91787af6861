// beatPhaseFeatures on hand-computed cases: where each frame sits in the beat, before, between and after beats.
#include "beats/BeatPhase.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ictus;

namespace
{
/** Feature k of frame f. */
float feature (const std::vector<float>& features, int frame, int k)
{
    return features[std::size_t (frame) * beatPhaseWidth + std::size_t (k)];
}
} // namespace

TEST (BeatPhase, RunsFromZeroOnEachBeatThroughAHalfBetweenBeats)
{
    // Beats at 0.5, 1.0, 1.5 s (120 BPM), 8 frames a second: frame 5 (0.625 s) is a quarter of the way, frame 6
    // halfway.
    const auto f = beatPhaseFeatures ({ 0.5, 1.0, 1.5 }, 20, 8.0);
    ASSERT_EQ (f.size(), 20u * beatPhaseWidth);
    EXPECT_NEAR (feature (f, 4, 0), 0.0, 1e-6); // on the beat at 0.5 s: sin 0, cos 1
    EXPECT_NEAR (feature (f, 4, 1), 1.0, 1e-6);
    EXPECT_NEAR (feature (f, 5, 0), 1.0, 1e-6); // a quarter: sin 1, cos 0
    EXPECT_NEAR (feature (f, 5, 1), 0.0, 1e-6);
    EXPECT_NEAR (feature (f, 6, 0), 0.0, 1e-6); // halfway: cos -1
    EXPECT_NEAR (feature (f, 6, 1), -1.0, 1e-6);
    for (int frame = 0; frame < 20; ++frame)
        EXPECT_NEAR (feature (f, frame, 2), 0.0, 1e-6) << "log2 (120 BPM / 120) at frame " << frame;
}

TEST (BeatPhase, ContinuesAtTheNearestBeatPeriodBeforeTheFirstAndAfterTheLastBeat)
{
    // Beats 1 s then 0.5 s apart: before the first beat the 1 s period continues, after the last the 0.5 s one.
    const auto f = beatPhaseFeatures ({ 1.0, 2.0, 2.5 }, 40, 8.0);
    EXPECT_NEAR (feature (f, 4, 1), -1.0, 1e-6) << "0.5 s: half a 1 s beat before the first";
    EXPECT_NEAR (feature (f, 2, 0), 1.0, 1e-6) << "0.25 s: a quarter past the beat that 1 s periods put at 0 s";
    EXPECT_NEAR (feature (f, 22, 1), -1.0, 1e-6) << "2.75 s: half a 0.5 s beat after the last";
    EXPECT_NEAR (feature (f, 24, 1), 1.0, 1e-6) << "3.0 s: a whole beat after the last";
    EXPECT_NEAR (feature (f, 0, 2), std::log2 (60.0 / 120.0), 1e-6) << "60 BPM before the first beat";
    EXPECT_NEAR (feature (f, 30, 2), 0.0, 1e-6) << "120 BPM after the last";
}

TEST (BeatPhase, IsZeroWithFewerThanTwoBeats)
{
    for (const std::vector<double>& beats : { std::vector<double> {}, std::vector<double> { 1.0 } })
        for (float v : beatPhaseFeatures (beats, 30, 30.0))
            EXPECT_EQ (v, 0.0f);
    EXPECT_TRUE (beatPhaseFeatures ({ 0.5, 1.0 }, 0, 30.0).empty());
}

namespace
{
/** Feature k of frame f of barPhaseFeatures. */
float barFeature (const std::vector<float>& features, int frame, int k)
{
    return features[std::size_t (frame) * barPhaseWidth + std::size_t (k)];
}
} // namespace

TEST (BarPhase, RunsThroughTheBarAndMarksItsMeter)
{
    // Beats every second, 3 to a bar, the first an upbeat (index 2): at 2.0 s the second beat of the bar, a third of
    // it.
    BeatGrid grid { { 0.0, 1.0, 2.0, 3.0, 4.0 }, { 2, 0, 1, 2, 0 }, { 3, 3, 3, 3, 3 } };
    const auto f = barPhaseFeatures (grid, 60, 10.0);
    ASSERT_EQ (f.size(), 60u * barPhaseWidth);
    const double third = 6.283185307179586 / 3.0;
    EXPECT_NEAR (barFeature (f, 10, 0), 0.0, 1e-6) << "downbeat at 1 s";
    EXPECT_NEAR (barFeature (f, 10, 1), 1.0, 1e-6);
    EXPECT_NEAR (barFeature (f, 20, 0), std::sin (third), 1e-6) << "a third of the bar at 2 s";
    EXPECT_NEAR (barFeature (f, 15, 0), std::sin (third / 2), 1e-6) << "a sixth at 1.5 s";
    EXPECT_NEAR (barFeature (f, 50, 1), std::cos (third), 1e-6) << "a beat after the last beat, the count goes on";
    for (int frame = 0; frame < 60; ++frame)
    {
        EXPECT_EQ (barFeature (f, frame, 2), 0.0f);
        EXPECT_EQ (barFeature (f, frame, 3), 1.0f) << "3 beats to the bar at frame " << frame;
        EXPECT_EQ (barFeature (f, frame, 4) + barFeature (f, frame, 5), 0.0f);
    }
}

TEST (BarPhase, IsZeroWithoutBarsOrWithFewerThanTwoBeats)
{
    for (const BeatGrid& grid : { BeatGrid { { 0.0, 1.0, 2.0 }, {}, {} }, BeatGrid { { 1.0 }, { 0 }, { 4 } } })
        for (float v : barPhaseFeatures (grid, 30, 10.0))
            EXPECT_EQ (v, 0.0f);
}
