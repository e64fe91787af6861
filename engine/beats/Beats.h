#pragma once

#include "ictus/Types.h"

#include <vector>

// The music's beats as the reference evaluation and the beat-phase condition take them: onset strength, tempo and
// librosa's tracker, pinned to librosa 0.10.0 / 0.10.1 semantics; engine/beats/README.md lists every rule and edge
// case.

namespace ictus
{

/** Settings of the music beat tracker; the defaults are the reference evaluation's (spec §7, §11). */
struct BeatTrackerOptions
{
    double frameRate = layout::melFps; ///< envelope frames per second (sr / hop = 46080 / 512 = 90)
    double startBpm = 120.0;           ///< centre of the log-normal tempo prior
    double stdBpm = 1.0;               ///< prior std in octaves
    double maxTempo = 320.0;           ///< tempi at or above this get no weight
    double acSize = 8.0;               ///< autocorrelation window in seconds (720 frames at 90 Hz)
    double tightness = 100.0;          ///< how strictly beats keep the estimated period
    bool trim = true;                  ///< drop weak leading and trailing beats
};

/** Beats at one frame rate: indices into the envelope and the same instants in seconds (index / frameRate). */
struct Beats
{
    std::vector<int> frames;     ///< ascending frame indices
    std::vector<double> seconds; ///< frames[i] / frameRate
    double tempo = 0.0;          ///< estimated BPM for music beats (0 when the envelope is silent); 0 for motion
};

/** librosa onset_strength(S = mel.T, lag 1, max_size 1, mean over bins, centre padding of 3 frames) on a row-major
    frames x bins mel: env[t] = mean_f max(0, S[t-2][f] - S[t-3][f]) for t >= 3, else 0 (spec §7). */
std::vector<double> onsetStrength (const float* mel, int frames, int bins);

/** onsetStrength on a ConductorMotion100 mel (90 Hz, 128 bins). */
std::vector<double> onsetStrength (const MelFrames& mel);

/** The time-mean of librosa's autocorrelation tempogram (Hann window of `window` frames, centred with linear-ramp
    padding, each frame divided by its max |value|): lags 0..window-1. */
std::vector<double> meanTempogram (const std::vector<double>& envelope, int window);

/** librosa 0.10 tempo(): mean autocorrelation tempogram (Hann, acSize s) weighted by the log-normal prior; BPM. */
double estimateTempo (const std::vector<double>& envelope, const BeatTrackerOptions& options = {});

/** librosa 0.10 beat_track(onset_envelope=...) dynamic-programming tracker at a given tempo; frame indices.
    An all-zero envelope gives no beats. */
std::vector<int> trackBeats (const std::vector<double>& envelope, double bpm, const BeatTrackerOptions& options = {});

/** librosa 0.10 beat_track on an onset envelope: tempo estimate, then the tracker (units: envelope frames). */
Beats beatTrack (const std::vector<double>& envelope, const BeatTrackerOptions& options = {});

/** Music beats of a 90 Hz mel as the reference BC metric takes them: onsetStrength then beatTrack. */
Beats musicBeats (const MelFrames& mel, const BeatTrackerOptions& options = {});

} // namespace ictus
