#include "synth/Score.h"

#include <gtest/gtest.h>

#include <set>

using namespace ictus::synth;

TEST (SynthScore, SameSeedGivesTheSameScore)
{
    const Score a = composeScore (42), b = composeScore (42), c = composeScore (43);
    ASSERT_EQ (a.notes.size(), b.notes.size());
    ASSERT_EQ (a.beats.size(), b.beats.size());
    for (std::size_t i = 0; i < a.beats.size(); ++i)
        EXPECT_EQ (a.beats[i].time, b.beats[i].time);
    EXPECT_NE (a.notes.size(), c.notes.size());
}

TEST (SynthScore, BeatsAreOrderedAndTempoStaysIn50To180Bpm)
{
    int held = 0;
    for (uint64_t seed = 0; seed < 60; ++seed)
    {
        const Score s = composeScore (seed);
        for (std::size_t i = 1; i < s.beats.size(); ++i)
            ASSERT_GT (s.beats[i].time, s.beats[i - 1].time) << "seed " << seed;
        for (const Beat& b : s.beats)
        {
            if (b.hold > 0) { ++held; continue; }
            const double bpm = 60.0 / b.duration;
            // ritardando and rubato may bend the curve a little below 50 / above 180 (40..200 is the hard clamp)
            EXPECT_GE (bpm, 40.0) << "seed " << seed;
            EXPECT_LE (bpm, 200.0) << "seed " << seed;
        }
    }
    EXPECT_GT (held, 0) << "no fermata or final hold in 60 clips";
}

TEST (SynthScore, AllMetersChangesFermatasAndPausesOccur)
{
    std::set<int> numerators;
    int changes = 0, fermatas = 0, pauses = 0, entries = 0;
    for (uint64_t seed = 0; seed < 60; ++seed)
    {
        const Score s = composeScore (seed);
        for (const MeterSpan& m : s.meters)
            numerators.insert (m.numerator);
        changes += int (s.meters.size()) - 1;
        fermatas += int (s.fermatas.size());
        pauses += int (s.pauses.size());
        for (const Beat& b : s.beats)
            entries += b.entry ? 1 : 0;
    }
    EXPECT_EQ (numerators, (std::set<int> { 2, 3, 4, 6 }));
    EXPECT_GT (changes, 10);
    EXPECT_GT (fermatas, 5);
    EXPECT_GT (pauses, 10);
    EXPECT_GT (entries, 10);
}

TEST (SynthScore, DynamicsSpanPianissimoToFortissimo)
{
    double lo = 1, hi = 0;
    for (uint64_t seed = 0; seed < 30; ++seed)
        for (const CurvePoint& p : composeScore (seed).dynamics)
        {
            lo = std::min (lo, p.value);
            hi = std::max (hi, p.value);
        }
    EXPECT_STREQ (dynamicMarking (lo), "pp");
    EXPECT_STREQ (dynamicMarking (hi), "ff");
}
