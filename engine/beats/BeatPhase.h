#pragma once

#include "beats/Beats.h"

#include <vector>

// Where each motion frame sits in the beat, from the music's tracked beats: a condition that tells the denoiser
// which way the baton should be moving. The reference music encoder sees +-0.2 s of mel and the reference
// denoiser mixes frames only through global linear attention, so neither can know how far the last beat is.

namespace ictus
{

/** Features per motion frame of beatPhaseFeatures. */
constexpr int beatPhaseWidth = 3;

/** (frames x beatPhaseWidth) row-major: sin and cos of 2 pi x the phase in the beat (0 on a beat, 0.5 halfway to
    the next), and log2(tempo / 120). Between tracked beats the phase runs linearly; before the first and after
    the last it continues at the local beat period. Without at least two beats (silence) every value is 0. */
std::vector<float> beatPhaseFeatures (const std::vector<double>& beatSeconds, int frames, double fps);

/** Features per motion frame of barPhaseFeatures. */
constexpr int barPhaseWidth = 6;

/** (frames x barPhaseWidth) row-major: sin and cos of 2 pi x the phase in the bar ((index in bar + phase in the
    beat) / beats per bar), and the bar's conducted beats one-hot as 2, 3, 4 or 6 (1 and 5 or more count as the
    nearest). Before the first and after the last beat the count continues at the local period. All 0 without
    two beats or without bars. */
std::vector<float> barPhaseFeatures (const BeatGrid& grid, int frames, double fps);

/** The beat tracker of the condition: looser than the metric's (tightness 30, prior centred on 80 BPM), since
    orchestral tempo bends and conductors beat slow music in slow beats. */
BeatTrackerOptions conditionTracker();

/** The beats (seconds) of `frames` row-major 128-bin mel rows as the condition tracks them without a beat network:
    onset strength, then librosa's tracker with conditionTracker. */
std::vector<double> conditionBeats (const float* mel, int frames);

/** beatPhaseFeatures of a 90 Hz mel's beats tracked with conditionTracker, at the motion rate (30 Hz, ceil(mel / 3)
 * frames). */
std::vector<float> beatPhaseFeatures (const MelFrames& mel);

/** The same for `frames` row-major rows of 128 bins anywhere in memory (a tail of a longer mel, a tensor's rows). */
std::vector<float> beatPhaseFeatures (const float* mel, int frames);

} // namespace ictus
