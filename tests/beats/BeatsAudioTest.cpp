// End to end: a 120 BPM click track as audio -> the §2 mel (engine/audio) -> music beats 0.5 s apart.
#include "audio/MelSpectrogram.h"
#include "beats/BeatPhase.h"
#include "beats/Beats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

/** Mono 22050 Hz audio of `seconds` with a 10 ms, 1 kHz Hann-windowed click every 60 / bpm s from 0.5 s. */
std::vector<float> clickAudio (double bpm, double seconds)
{
    const int rate = 22050, clickLength = 220;
    std::vector<float> samples (std::size_t (seconds * rate), 0.0f);
    for (double t = 0.5; t < seconds; t += 60.0 / bpm)
        for (int i = 0; i < clickLength; ++i)
        {
            const auto at = std::size_t (std::lround (t * rate)) + std::size_t (i);
            if (at < samples.size())
                samples[at] = float (0.8 * std::sin (2.0 * M_PI * 1000.0 * i / rate)
                                     * (0.5 - 0.5 * std::cos (2.0 * M_PI * i / clickLength)));
        }
    return samples;
}

} // namespace

TEST (MusicBeatsEndToEnd, ClickTrackAt120BpmGivesBeatsHalfASecondApart)
{
    const auto mel = ictus::melSpectrogram (clickAudio (120.0, 30.0));
    ASSERT_EQ (mel.frames, 2700);
    const auto beats = ictus::musicBeats (mel);
    EXPECT_NEAR (beats.tempo, 120.0, 1e-9);
    ASSERT_GE (beats.seconds.size(), 55u); // 60 clicks, minus the trimmed ends
    double worstInterval = 0.0, worstOffset = 0.0;
    for (std::size_t i = 0; i < beats.seconds.size(); ++i)
    {
        if (i > 0)
            worstInterval = std::max (worstInterval, std::abs (beats.seconds[i] - beats.seconds[i - 1] - 0.5));
        // The nearest click (clicks at 0.5 + 0.5 k s).
        const double click = 0.5 * std::max (1.0, std::round (beats.seconds[i] / 0.5));
        worstOffset = std::max (worstOffset, std::abs (beats.seconds[i] - click));
    }
    EXPECT_LE (worstInterval, 1.0 / 30.0 + 1e-9) << "beats are 0.5 s apart within one motion frame";
    EXPECT_LE (worstOffset, 1.0 / 30.0 + 1e-9) << "beats lie within one motion frame of the clicks";
    std::printf ("[ measured ] %zu beats, tempo %.3f BPM, worst |interval - 0.5 s| = %.4f s, worst offset from the "
                 "click = %.4f s\n",
                 beats.seconds.size(), beats.tempo, worstInterval, worstOffset);
}

TEST (MusicBeatsEndToEnd, BeatPhaseOfAClickTrackIsZeroAtTheClicksAndHalfBetweenThem)
{
    const auto mel = ictus::melSpectrogram (clickAudio (120.0, 30.0));
    const auto f = ictus::beatPhaseFeatures (mel);
    ASSERT_EQ (f.size(), std::size_t (900) * ictus::beatPhaseWidth);
    double worstOnClick = 1.0, worstBetween = -1.0;
    for (int frame = 60; frame < 840; frame += 15) // clicks every 15 motion frames from frame 15; skip the ends
    {
        const auto cosine = [&] (int k) { return double (f[std::size_t (k) * ictus::beatPhaseWidth + 1]); };
        worstOnClick = std::min (worstOnClick, std::max ({ cosine (frame - 1), cosine (frame), cosine (frame + 1) }));
        worstBetween = std::max (worstBetween, std::min ({ cosine (frame + 7), cosine (frame + 8) }));
    }
    EXPECT_GT (worstOnClick, 0.9) << "within a motion frame of every click the phase is near 0 (cos near 1)";
    EXPECT_LT (worstBetween, -0.9) << "halfway between clicks it is near 0.5 (cos near -1)";
    EXPECT_NEAR (f[100 * ictus::beatPhaseWidth + 2], 0.0, 0.01) << "log2 (120 / 120)";
}
