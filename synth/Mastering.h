#pragma once

#include "synth/Audio.h"

#include <cstdint>

namespace ictus::synth
{

/** A feed-forward compressor, linked across the channels, with a hard or soft knee. */
struct Compressor
{
    bool active = false;
    bool rms = true; ///< detector: RMS over 10 ms, else a peak follower (instant rise, falls at the release time)
    double thresholdDb = 0; ///< relative to the clip's programme level (its gated RMS, programmeLevelDb)
    double ratio = 1;       ///< input dB above the threshold per output dB
    double attackMs = 10, releaseMs = 150;
    double kneeDb = 0;   ///< width of the soft knee (0 = hard)
    double makeupDb = 0; ///< gain after the compression
};

/** A look-ahead peak limiter: no sample leaves above the ceiling, with no delay between input and output. */
struct Limiter
{
    bool active = false;
    double ceilingDb = -1;  ///< dBFS
    double lookaheadMs = 5; ///< the gain falls over this long before a peak
    double releaseMs = 80;  ///< and recovers with this time constant after it
    double driveDb = 0; ///< without a loudness target: how far the peak is pushed above the ceiling into the limiter
};

/** The mastering drawn for one clip: compressor, limiter, loudness normalisation (each may be off). */
struct Mastering
{
    Compressor compressor;
    Limiter limiter;
    bool loudness = false; ///< normalise to loudnessLufs (else the chain's peak normalisation sets the level)
    double loudnessLufs = -23;
};

/** Draws a mastering chain: compressor in 50 % of clips (ratio 1.5-8, threshold -6..+8 dB re the programme level,
    attack 1-50 ms, release 40-600 ms), limiter in 60 % (ceiling -3..-0.1 dBFS, look-ahead 1-8 ms, drive 0-10 dB),
    loudness normalisation in 60 % (target -30..-12 LUFS). */
Mastering drawMastering (uint64_t seed);

/** Integrated loudness in LUFS after ITU-R BS.1770-4: K-weighting (the standard's shelf and high-pass, designed for
    the audio's rate), 400-ms blocks every 100 ms, the -70 LUFS absolute and -10 LU relative gates; -inf for silence. */
double integratedLoudness (const StereoAudio& audio);

/** The programme level in dBFS: the RMS (the channels' mean) over the same gated blocks, unweighted. */
double programmeLevelDb (const StereoAudio& audio);

/** Compresses in place with the threshold at thresholdDbfs (absolute; the compressor's own thresholdDb is ignored). */
void compress (StereoAudio& audio, const Compressor& compressor, double thresholdDbfs);

/** Limits in place to the limiter's ceiling (its driveDb is ignored here). */
void limit (StereoAudio& audio, const Limiter& limiter);

/** Scales the audio to an integrated loudness (silence stays silent). */
void normaliseLoudness (StereoAudio& audio, double targetLufs);

/** Applies the mastering in place: the compressor; then, with a loudness target, the gain that meets it (through the
    limiter when active, refined until within 0.05 dB; without a limiter the gain stops where the peak reaches
    -1 dBFS); with no target but a limiter, the peak pushed driveDb above the ceiling into it. Returns true when it set
    the final level (a loudness target), false when the caller's peak normalisation should. */
bool master (StereoAudio& audio, const Mastering& mastering);

} // namespace ictus::synth
