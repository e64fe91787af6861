#pragma once

#include "ictus/Types.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace ictus
{

/** How the streaming mel chooses the power_to_db reference, since §2's ref (the whole file's max) is unknown
    while audio is still arriving. Frames are emitted once and never revised.

    - RunningMax (default): ref = the largest mel power seen so far (including the frame being normalized), but never
      below `floorPower`. Once the loudest moment of the piece has passed, frames are exactly the whole-file result;
      before it they are brighter (the reference is lower). The floor keeps a quiet intro or silence from being
      blown up to full scale.
    - Fixed: ref = `fixedPower` for every frame (a calibrated level; values above it clip to 1).
    For a given reference, the streaming frames equal normalizeMel(melPower(whole signal), ref) at the STFT rate
    exactly (same kernel), and the 90 Hz output uses the nominal ratio 245/256 STFT frames per 90 Hz frame, where
    the whole-file resize uses (1 + floor(n/256)) / floor(n*90/22050): the two time grids drift apart by at most
    about 2 STFT frames (23 ms) over a whole file.

    Measured (tests/audio/StreamingMelTest.cpp, 30 s of synthetic music with a quiet 2-s intro and a ~27 dB crescendo
    peaking at 16.5 s, fed at 44.1 kHz), against the whole-file §2 mel, values in [0, 1]:
    - grid only (Fixed at the whole-file max): mean |diff| 0.0001, max 0.0067;
    - RunningMax: mean 0.081, max 0.35 overall; 0 (bit-identical up to the grid) after the loudest frame;
    - Fixed = 100 (ref 9 dB below this piece's max 812): mean 0.10 (a constant +9/80 offset where unclipped).
    Output frames are emitted about 4 frames (45 ms) after their audio arrives; latencySamples() gives the bound. */
struct StreamingMelOptions
{
    enum class Normalization
    {
        RunningMax,
        Fixed
    };

    int inputRate = layout::sampleRate; ///< host rate; resampled to 22050 Hz internally
    Normalization normalization = Normalization::RunningMax;
    float floorPower = 1.0f;   ///< RunningMax: the lowest reference used
    float fixedPower = 100.0f; ///< Fixed: the reference power (mel power units)
};

/** The §2 mel computed chunk by chunk as audio arrives; emits each 90 Hz frame as soon as it is final. */
class StreamingMel
{
public:
    /** A streaming mel for audio at options.inputRate. */
    explicit StreamingMel (const StreamingMelOptions& options = {});
    ~StreamingMel();
    StreamingMel (StreamingMel&&) noexcept;
    StreamingMel& operator= (StreamingMel&&) noexcept;

    /** Feeds count mono samples at the input rate and appends the newly final 90 Hz frames to out.
        Throws ictus::Error after finish() (reset() first). */
    void push (const float* samples, std::size_t count, MelFrames& out);

    /** Ends the stream (zero padding after the last sample, as §2's centred STFT) and appends the last frames, so
        that the total is melFrameCount(resampled length). A second call does nothing. */
    void finish (MelFrames& out);

    /** Starts a new stream with the same options (forgets audio, frames and the running max). */
    void reset();

    /** The reference power the next frame would use (RunningMax: the running max so far, floored). */
    float currentReference() const;

    /** Input samples fed so far. */
    std::size_t samplesFed() const;

    /** 90 Hz frames emitted so far. */
    int framesEmitted() const;

    /** Delay in input samples between a sample arriving and the last 90 Hz frame it affects being emitted
        (the STFT half-window plus the resampler's and resize's look-ahead), approximately. */
    std::size_t latencySamples() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl;
};

} // namespace ictus
