// The beat and bar decoders on activations made from known beats: a steady tempo, a tempo that doubles, a meter
// that changes, silence.
#include "beats/BeatDecoder.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ictus;

namespace
{
/** Activations at 30 fps: `peak` on the frame nearest each time (half on its neighbours), `floor` elsewhere. */
std::vector<float> activationFor (const std::vector<double>& times, int frames, float peak = 0.9f, float floor = 0.02f)
{
    std::vector<float> a (std::size_t (frames), floor);
    for (double t : times)
    {
        const int f = int (std::lround (t * 30.0));
        for (int g = f - 1; g <= f + 1; ++g)
            if (g >= 0 && g < frames)
                a[std::size_t (g)] = std::max (a[std::size_t (g)], g == f ? peak : peak / 2);
    }
    return a;
}

/** How many of `expected` have a decoded beat within `tolerance` seconds. */
int matched (const std::vector<double>& expected, const std::vector<double>& decoded, double tolerance)
{
    int n = 0;
    for (double e : expected)
        for (double d : decoded)
            if (std::abs (d - e) <= tolerance)
            {
                ++n;
                break;
            }
    return n;
}
} // namespace

TEST (BeatDecoder, FindsTheBeatsOfASteadyTempo)
{
    std::vector<double> beats;
    for (double t = 0.5; t < 20.0; t += 0.52) // 115.4 BPM: 15.6 frames, not a whole number of them
        beats.push_back (t);
    const auto decoded = decodeBeats (activationFor (beats, 600));
    EXPECT_GE (matched (beats, decoded, 0.04), int (beats.size()) - 1);
    EXPECT_LE (decoded.size(), beats.size() + 1);
}

TEST (BeatDecoder, FollowsATempoThatDoublesOverThePiece)
{
    // 70 BPM to 140 BPM over 40 s (librosa's tracker keeps one tempo per piece).
    std::vector<double> beats;
    for (double t = 0.4; t < 40.0; t += 60.0 / (70.0 + 70.0 * t / 40.0))
        beats.push_back (t);
    const auto decoded = decodeBeats (activationFor (beats, 1200));
    EXPECT_GE (matched (beats, decoded, 0.05), int (beats.size() * 95 / 100))
        << decoded.size() << " decoded of " << beats.size();
    EXPECT_LE (decoded.size(), beats.size() + 2);
}

TEST (BeatDecoder, WeakBeatsBetweenStrongOnesAreBeatsNotAHalvedTempo)
{
    // 120 BPM whose every other beat the network marks only weakly (0.08, as on real music it did not train on).
    // A beat observes a where other positions observe (1 - a) / 15, so any a above about 1/16 favours a beat; the
    // normalized transitions' cost per beat raised that bar to about 0.1 and halved the tempo.
    std::vector<double> strong, weak, all;
    for (double t = 0.5; t + 0.5 < 30.0; t += 1.0) // the last weak beat, too, inside the 900 frames
        strong.push_back (t), weak.push_back (t + 0.5), all.push_back (t), all.push_back (t + 0.5);
    auto activation = activationFor (strong, 900);
    for (double t : weak)
        activation[std::size_t (std::lround (t * 30.0))] = 0.08f;
    const auto decoded = decodeBeats (activation);
    EXPECT_GE (matched (all, decoded, 0.04), int (all.size()) - 2) << decoded.size() << " decoded of " << all.size();
    BeatDecoderOptions madmom;
    madmom.normalizedTempoChange = true; // as it was measured: the flat prior and the softer tempo change of then
    madmom.preferredOctaves = 0.0;
    madmom.tempoChange = 30.0;
    const auto halved = decodeBeats (activation, madmom);
    EXPECT_LE (matched (weak, halved, 0.04), int (weak.size()) / 4) << "the normalized transitions skip the weak beats";
    EXPECT_GE (matched (strong, halved, 0.04), int (strong.size()) - 1);
}

TEST (BeatDecoder, ATempoPriorBeatsFastEvenPulsesInTwoAsAConductorWould)
{
    // Even, weak pulses at 200 BPM (fast quavers): every pulse is a beat without the prior; with it (centred on
    // 100 BPM), every other one, the level a conductor beats.
    std::vector<double> pulses;
    for (double t = 0.5; t < 30.0; t += 0.3)
        pulses.push_back (t);
    const auto activation = activationFor (pulses, 900, 0.3f);
    auto medianBpm = [] (const std::vector<double>& beats)
    {
        std::vector<double> periods;
        for (std::size_t i = 1; i < beats.size(); ++i)
            periods.push_back (beats[i] - beats[i - 1]);
        std::nth_element (periods.begin(), periods.begin() + std::ptrdiff_t (periods.size() / 2), periods.end());
        return periods.empty() ? 0.0 : 60.0 / periods[periods.size() / 2];
    };
    BeatDecoderOptions flat;
    flat.preferredOctaves = 0.0;
    EXPECT_NEAR (medianBpm (decodeBeats (activation, flat)), 200.0, 5.0);
    const auto conducted = decodeBeats (activation);
    EXPECT_NEAR (medianBpm (conducted), 100.0, 3.0);
    EXPECT_GE (matched (pulses, conducted, 0.04), int (conducted.size()) - 1) << "the beats fall on pulses";
}

TEST (BeatDecoder, GivesNoBeatsForTooShortAnInputAndRefusesBadSettings)
{
    EXPECT_TRUE (decodeBeats ({}).empty());
    EXPECT_TRUE (decodeBeats ({ 0.9f }).empty());
    BeatDecoderOptions bad;
    bad.maxBpm = bad.minBpm;
    EXPECT_THROW (decodeBeats (std::vector<float> (100, 0.1f), bad), std::exception);
    BeatDecoderOptions negativeWidth;
    negativeWidth.preferredOctaves = -1.0;
    EXPECT_THROW (decodeBeats (std::vector<float> (100, 0.1f), negativeWidth), std::exception);
}

TEST (BarDecoder, FindsTheDownbeatsThroughAMeterChange)
{
    // 24 beats a second apart: four bars of 3 (a downbeat every third beat), then three bars of 4.
    std::vector<double> beats, downbeats;
    std::vector<int> index, perBar;
    for (int b = 0; b < 24; ++b)
    {
        beats.push_back (1.0 + b);
        const int bar = b < 12 ? 3 : 4, i = b < 12 ? b % 3 : (b - 12) % 4;
        index.push_back (i);
        perBar.push_back (bar);
        if (i == 0)
            downbeats.push_back (beats.back());
    }
    const auto grid = decodeBars (beats, activationFor (downbeats, 800, 0.8f, 0.1f));
    ASSERT_TRUE (grid.hasBars());
    EXPECT_EQ (grid.indexInBar, index);
    EXPECT_EQ (grid.beatsPerBar, perBar);
}

TEST (BarDecoder, EvenActivationsWithoutAccentsGiveThePreferredMeterNotTheLongest)
{
    // Clicks without accents: the downbeat activation is the same low value on every beat.
    std::vector<double> beats;
    for (int b = 0; b < 40; ++b)
        beats.push_back (0.5 + 0.5 * b);
    const std::vector<float> even (700, 0.1f);
    const auto grid = decodeBars (beats, even);
    ASSERT_TRUE (grid.hasBars());
    EXPECT_EQ (grid.beatsPerBar.front(), 4);
    EXPECT_EQ (grid.beatsPerBar.back(), 4);
    BarDecoderOptions absolute;
    absolute.relative = false;
    absolute.preference = 0.0;
    EXPECT_EQ (decodeBars (beats, even, 30.0, absolute).beatsPerBar.front(), 6)
        << "the activation as it is favours the fewest downbeats";
    BarDecoderOptions inThree;
    inThree.preferredMeter = 3;
    EXPECT_EQ (decodeBars (beats, even, 30.0, inThree).beatsPerBar.front(), 3);
}

TEST (BarDecoder, LeavesTheBarsUnknownWithoutBeatsOrActivations)
{
    EXPECT_FALSE (decodeBars ({}, std::vector<float> (30, 0.5f)).hasBars());
    EXPECT_FALSE (decodeBars ({ 0.5, 1.0 }, {}).hasBars());
}
