#include "synth/Score.h"

#include <gtest/gtest.h>

#include <algorithm>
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

TEST (SynthScore, BeatsAreOrderedAndTempoSpans40To200Bpm)
{
    int held = 0, slow = 0, fast = 0;
    for (uint64_t seed = 0; seed < 60; ++seed)
    {
        const Score s = composeScore (seed);
        for (std::size_t i = 1; i < s.beats.size(); ++i)
            ASSERT_GT (s.beats[i].time, s.beats[i - 1].time) << "seed " << seed;
        for (const Beat& b : s.beats)
        {
            if (b.hold > 0)
            {
                ++held;
                continue;
            }
            const double bpm = 60.0 / b.duration;
            EXPECT_GE (bpm, 40.0 - 1e-9) << "seed " << seed;
            EXPECT_LE (bpm, 200.0 + 1e-9) << "seed " << seed;
            slow += bpm < 50 ? 1 : 0;
            fast += bpm > 180 ? 1 : 0;
        }
    }
    EXPECT_GT (held, 0) << "no fermata or final hold in 60 clips";
    EXPECT_GT (slow, 20) << "conducted beats under 50 BPM";
    EXPECT_GT (fast, 20) << "conducted beats over 180 BPM";
}

TEST (SynthScore, FastCommonTimeIsConductedInTwo)
{
    // 4/4 drawn over 150 BPM is conducted in half notes (alla breve, 75-100 conducted BPM before any accelerando);
    // each conducted-beat count starts a meter span of its own, so truth.json's conductedBeatsPerBar is exact.
    int allaBreve = 0;
    for (uint64_t seed = 0; seed < 80; ++seed)
    {
        const Score s = composeScore (seed);
        for (std::size_t i = 0; i < s.meters.size(); ++i)
        {
            const MeterSpan& m = s.meters[i];
            const double end = i + 1 < s.meters.size() ? s.meters[i + 1].start : 1e9;
            allaBreve += m.numerator == 4 && m.beatsPerBar == 2 ? 1 : 0;
            for (const Beat& b : s.beats)
                if (b.sounding && b.time >= m.start && b.time < end)
                {
                    ASSERT_EQ (b.beatsPerBar, m.beatsPerBar) << "seed " << seed;
                    const bool allaBreveBeat = m.numerator == 4 && m.beatsPerBar == 2 && b.hold == 0;
                    EXPECT_TRUE (! allaBreveBeat || 60.0 / b.duration <= 100 * 1.3 * 1.07) << "seed " << seed;
                }
        }
    }
    EXPECT_GT (allaBreve, 5);
}

TEST (SynthScore, SomeClipsHaveNoPercussion)
{
    // Textures without the timpani (strings, winds, brass, solo lines, pizzicato, soft tutti): whole clips without it.
    int without = 0;
    for (uint64_t seed = 0; seed < 60; ++seed)
    {
        const Score s = composeScore (seed);
        without += std::none_of (s.notes.begin(), s.notes.end(), [] (const Note& n) { return n.channel == 5; }) ? 1 : 0;
        for (const Note& n : s.notes)
            ASSERT_NE (n.channel, 9) << "no General MIDI drum channel";
    }
    EXPECT_GT (without, 5);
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
