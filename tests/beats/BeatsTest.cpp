// Music beats (onset strength + beat tracker): hand cases, click tracks, tempo change, silence.
#include "beats/Beats.h"

#include "ictus/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace
{

using ictus::Beats;

/** A 90 Hz mel of `seconds` whose every bin jumps to 1 at each click frame and is 0 elsewhere. */
ictus::MelFrames clickMel (const std::vector<int>& clickFrames, int frames)
{
    ictus::MelFrames mel;
    mel.frames = frames;
    mel.values.assign (std::size_t (frames) * 128, 0.0f);
    for (int c : clickFrames)
        std::fill_n (mel.values.begin() + std::ptrdiff_t (c) * 128, 128, 1.0f);
    return mel;
}

/** Click frames round(k * 60 / bpm * 90) from `from` s to `to` s. */
std::vector<int> clickFrames (double bpm, double from, double to)
{
    std::vector<int> frames;
    for (double t = from; t < to - 1e-9; t += 60.0 / bpm)
        frames.push_back (int (std::lround (t * 90.0)));
    return frames;
}

/** The distance in frames from f to the nearest of the clicks. */
int nearest (int f, const std::vector<int>& clicks)
{
    int best = 1 << 30;
    for (int c : clicks)
        best = std::min (best, std::abs (f - c));
    return best;
}

} // namespace

TEST (OnsetStrength, HandComputedWithThreeFramePaddingAndBinMean)
{
    // 5 frames x 2 bins. env[t] = mean_f max(0, S[t-2][f] - S[t-3][f]) for t >= 3.
    const std::vector<float> mel { 0.0f, 1.0f, /**/ 0.5f, 0.25f, /**/ 0.75f, 1.0f, /**/ 0.0f, 0.0f, /**/ 1.0f, 1.0f };
    const auto env = ictus::onsetStrength (mel.data(), 5, 2);
    ASSERT_EQ (env.size(), 5u);
    EXPECT_DOUBLE_EQ (env[0], 0.0);
    EXPECT_DOUBLE_EQ (env[1], 0.0);
    EXPECT_DOUBLE_EQ (env[2], 0.0);
    EXPECT_DOUBLE_EQ (env[3], (0.5 + 0.0) / 2.0);   // frame1 - frame0 = (+0.5, -0.75)
    EXPECT_DOUBLE_EQ (env[4], (0.25 + 0.75) / 2.0); // frame2 - frame1 = (+0.25, +0.75)
}

TEST (OnsetStrength, RejectsAMelOfTheWrongSize)
{
    ictus::MelFrames mel;
    mel.frames = 10;
    mel.values.assign (100, 0.0f);
    EXPECT_THROW (ictus::onsetStrength (mel), ictus::Error);
}

class ClickTrack : public ::testing::TestWithParam<double>
{
};

TEST_P (ClickTrack, TempoAndBeatsFollowTheClicks)
{
    const double bpm = GetParam();
    const auto clicks = clickFrames (bpm, 0.5, 60.0);
    const auto beats = ictus::musicBeats (clickMel (clicks, 5400));
    // The tempo grid is 5400 / lag; these tempi are on it exactly. librosa's prior (log-normal around 120 BPM, one
    // octave std) makes a pure 180 BPM click train read as 90 BPM (the lag-60 autocorrelation is nearly as strong
    // and the prior favours it); the numpy port agrees (scripts/fixtures/beats_fixtures.py). Beats then fall on
    // every other click.
    const double expectedTempo = bpm > 170.0 ? bpm / 2.0 : bpm;
    EXPECT_NEAR (beats.tempo, expectedTempo, 1e-9);
    const std::size_t expectedBeats = std::size_t (std::lround (clicks.size() * expectedTempo / bpm));
    ASSERT_GE (beats.frames.size(), expectedBeats - 3) << "at most the trimmed first/last beats are missing";
    for (int f : beats.frames)
        EXPECT_LE (nearest (f, clicks), 3) << "beat " << f << " is more than one motion frame from a click";
    for (std::size_t i = 1; i < beats.frames.size(); ++i)
        EXPECT_NEAR (beats.seconds[i] - beats.seconds[i - 1], 60.0 / expectedTempo, 1.0 / 30.0 + 1e-9);
}

INSTANTIATE_TEST_SUITE_P (Tempi, ClickTrack, ::testing::Values (60.0, 90.0, 120.0, 150.0, 180.0));

TEST (MusicBeats, ClickOnsetLandsTwoFramesLateAsInTheReference)
{
    // onset_strength's centre padding (3 frames for lag 1) puts a click at frame c on envelope frame c + 2.
    const auto clicks = clickFrames (120.0, 0.5, 60.0);
    const auto env = ictus::onsetStrength (clickMel (clicks, 5400));
    for (int c : clicks)
    {
        if (c + 2 < 5400)
        {
            EXPECT_DOUBLE_EQ (env[std::size_t (c + 2)], 1.0);
        }
    }
    const auto beats = ictus::musicBeats (clickMel (clicks, 5400));
    for (int f : beats.frames)
        EXPECT_EQ (nearest (f - 2, clicks), 0);
}

TEST (MusicBeats, TempoChangeTracksTheDominantHalf)
{
    // 36 s at 120 BPM, then 24 s at 90 BPM: the global tempo is one of the two, the beats are ordered and in
    // range, and in the half whose tempo won, they sit on the clicks.
    auto first = clickFrames (120.0, 0.5, 36.0), second = clickFrames (90.0, 36.0, 60.0);
    auto clicks = first;
    clicks.insert (clicks.end(), second.begin(), second.end());
    const auto beats = ictus::musicBeats (clickMel (clicks, 5400));
    ASSERT_TRUE (std::abs (beats.tempo - 120.0) < 1e-9 || std::abs (beats.tempo - 90.0) < 1e-9) << beats.tempo;
    EXPECT_TRUE (std::is_sorted (beats.frames.begin(), beats.frames.end()));
    ASSERT_FALSE (beats.frames.empty());
    EXPECT_GE (beats.frames.front(), 0);
    EXPECT_LT (beats.frames.back(), 5400);
    const bool fastWon = std::abs (beats.tempo - 120.0) < 1e-9;
    int inHalf = 0, onClick = 0;
    for (int f : beats.frames)
        if ((f < 36 * 90) == fastWon)
        {
            ++inHalf;
            onClick += nearest (f, clicks) <= 3;
        }
    ASSERT_GT (inHalf, 10);
    EXPECT_GE (onClick, int (0.9 * inHalf));
}

TEST (MusicBeats, SilenceGivesNoBeatsAndZeroTempo)
{
    const auto beats = ictus::musicBeats (clickMel ({}, 5400));
    EXPECT_TRUE (beats.frames.empty());
    EXPECT_TRUE (beats.seconds.empty());
    EXPECT_EQ (beats.tempo, 0.0);
    EXPECT_TRUE (ictus::musicBeats (clickMel ({}, 0)).frames.empty());
}

TEST (MusicBeats, ConstantMelIsSilentToTheOnsetDetector)
{
    ictus::MelFrames mel;
    mel.frames = 900;
    mel.values.assign (900 * 128, 0.7f);
    EXPECT_TRUE (ictus::musicBeats (mel).frames.empty());
}

TEST (MusicBeats, BadTempoIsAClearError)
{
    const std::vector<double> env (100, 1.0);
    EXPECT_THROW (ictus::trackBeats (env, 0.0), ictus::Error);
    EXPECT_THROW (ictus::trackBeats (env, 1e9), ictus::Error);
}
