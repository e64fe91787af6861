#pragma once

#include "ictus/Types.h"

#include <cstddef>
#include <string>
#include <vector>

namespace ictus
{

/** ConductorMotion100's mel settings (spec §2, librosa >= 0.10 defaults). */
namespace melspec
{
constexpr int nFft = 2048;            ///< STFT size, periodic Hann window of the same length
constexpr int hop = 256;              ///< STFT hop in samples (86.13 frames per second at 22050 Hz)
constexpr int fftBins = nFft / 2 + 1; ///< 1025 frequency bins
constexpr double amin = 1e-10;        ///< power floor of power_to_db
constexpr double topDb = 80.0;        ///< dynamic range kept below the reference
/** The nominal STFT frames per 90 Hz frame (22050 / 256 / 90 = 245 / 256): the streaming path's resize ratio. */
constexpr double nominalScale = 245.0 / 256.0;
} // namespace melspec

/** Mel power at the STFT rate: frames x 128, row-major, bins in ASCENDING frequency (before the flip). */
struct MelPower
{
    int frames = 0;
    std::vector<float> values; ///< frames * layout::melBins, linear power (|STFT|^2 through the Slaney filterbank)

    /** The largest value (the power_to_db ref = max of §2), 0 when empty. */
    float maxValue() const;
};

/** STFT frame count of §2: 1 + floor(samples / 256). */
int stftFrameCount (std::size_t samples);

/** 90 Hz frame count of §2: int(samples / 22050 * 90), computed as Python does (double, truncation). */
int melFrameCount (std::size_t samples);

/** The Slaney mel filterbank of librosa.filters.mel(sr=22050, n_fft=2048, n_mels=128), 128 x 1025 row-major. */
const std::vector<float>& slaneyMelFilterbank();

/** Step 4 of §2: centred (zero-padded) STFT, periodic Hann, power 2, Slaney mel. samples22k is mono at 22050 Hz. */
MelPower melPower (const std::vector<float>& samples22k);

/** Steps 5-7 of §2 on one frame of 128 ascending powers: dB re refPower clipped at -80, (dB + 80) / 80, flipped.
    Writes 128 values (row 0 = highest band) to out. */
void normalizeMelFrame (const float* power, float refPower, float* out);

/** Steps 5-7 on every frame, with ref = refPower (§2 uses power.maxValue()). Frames x 128, flipped. */
std::vector<float> normalizeMel (const MelPower& power, float refPower);

/** Step 8 of §2: OpenCV INTER_LINEAR resize along time from srcFrames to dstFrames (rows of 128 values). */
MelFrames resizeFrames (const std::vector<float>& normalized, int srcFrames, int dstFrames);

/** The whole §2 pipeline on mono 22050 Hz audio: (T90, 128) values in [0, 1], row 0 of each frame the highest band.
    Throws ictus::Error when the audio is shorter than one 90 Hz frame (245 samples). */
MelFrames melSpectrogram (const std::vector<float>& samples22k);

/** Resample mono audio at any rate to 22050 Hz + melSpectrogram (for audio already in memory, e.g. synthesized). */
MelFrames melFromSamples (const std::vector<float>& mono, int sampleRate);

/** Decode + resample to 22050 Hz + melSpectrogram. maxSeconds > 0 keeps only the first maxSeconds of the
    resampled audio (the DC visualization's 60-s cap); 0 keeps everything. Decoder errors propagate. */
MelFrames melFromFile (const std::string& path, double maxSeconds = 0.0);

/** Mono audio at any rate to 22050 Hz (the decode + resample half of melFromFile), optionally capped. */
std::vector<float> loadForMel (const std::string& path, double maxSeconds = 0.0);

/** Seconds [start, start + duration) of a file (duration 0: to the end), cut at the file's own rate, mixed to mono
    and resampled to 22050 Hz, read block by block so that only the result is ever held (an hour: 318 MB, where
    the whole decoded stereo file at 44.1 kHz is 1.27 GB). Empty when start is past the end; decoder errors
    propagate. */
std::vector<float> loadExcerptForMel (const std::string& path, double startSeconds, double durationSeconds);

} // namespace ictus
