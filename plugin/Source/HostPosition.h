#pragma once

#include <cstdint>

namespace juce
{
class AudioPlayHead;
}

namespace ictus
{

/** A trivially copyable snapshot of the host's transport for one audio block; every field may be missing. */
struct HostPosition
{
    double sampleRate = 0.0;        ///< the host rate of the block
    std::int64_t timeInSamples = 0; ///< valid when hasTime
    double ppq = 0.0;               ///< valid when hasPpq
    double bpm = 0.0;               ///< valid when hasBpm
    int timeSigNumerator = 4;       ///< valid when hasTimeSignature
    int timeSigDenominator = 4;     ///< valid when hasTimeSignature
    double barStartPpq = 0.0;       ///< the PPQ of the last bar start, valid when hasBarStart
    double loopStartPpq = 0.0;      ///< valid when hasLoop
    double loopEndPpq = 0.0;        ///< valid when hasLoop
    bool hasTime = false;           ///< a time in samples (or seconds) was given
    bool hasPpq = false;            ///< a PPQ position was given
    bool hasBpm = false;            ///< a tempo was given
    bool hasTimeSignature = false;  ///< a time signature was given
    bool hasBarStart = false;       ///< the last bar start was given
    bool hasLoop = false;           ///< loop points were given
    bool playing = false;           ///< the transport is playing
    bool looping = false;           ///< the transport is looping

    /** The block's position in seconds on the host timeline, or a negative value when the host gave none. */
    double seconds() const noexcept;

    /** Reads the play head (may be null) without allocating; fields the host does not give stay missing. */
    static HostPosition read (juce::AudioPlayHead* playHead, double sampleRate) noexcept;
};

} // namespace ictus
