#pragma once

#include "ictus/Types.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace ictus
{

/** Resamples mono audio with libswresample's soxr engine (20-bit precision, like librosa 0.10's soxr_hq).
    The output has ceil(n * toRate / fromRate) samples and is time-aligned with the input (no added delay),
    as librosa.resample returns. Rates from 8 kHz to 192 kHz (any positive rate works); bad rates throw. */
std::vector<float> resample (const std::vector<float>& mono, int fromRate, int toRate = layout::sampleRate);

/** A resampler fed chunk by chunk (the plugin's host audio). Concatenating every push() output and the
    finish() output gives the same samples as resample() on the whole signal, up to the last-bit rounding. */
class StreamingResampler
{
public:
    /** A mono resampler from fromRate to toRate (same engine and settings as resample()). */
    StreamingResampler (int fromRate, int toRate = layout::sampleRate);
    ~StreamingResampler();
    StreamingResampler (StreamingResampler&&) noexcept;
    StreamingResampler& operator= (StreamingResampler&&) noexcept;

    /** Feeds count samples and appends whatever output became final to out. */
    void push (const float* samples, std::size_t count, std::vector<float>& out);

    /** Ends the stream: appends the remaining output so the total is ceil(fed * toRate / fromRate) samples. */
    void finish (std::vector<float>& out);

    /** Forgets everything fed so far (same rates). */
    void reset();

    /** The input rate. */
    int inputRate() const noexcept { return fromRate; }

    /** The output rate. */
    int outputRate() const noexcept { return toRate; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl;
    int fromRate = 0;
    int toRate = 0;
};

} // namespace ictus
