#include "audio/StreamingMel.h"

#include "audio/MelKernel.h"
#include "audio/MelSpectrogram.h"
#include "audio/Resampler.h"
#include "ictus/Error.h"

#include <algorithm>

namespace ictus
{

struct StreamingMel::Impl
{
    explicit Impl (const StreamingMelOptions& o) : options (o), resampler (o.inputRate, layout::sampleRate)
    {
        check (o.floorPower >= 0.0f && o.fixedPower >= 0.0f, "streaming mel: reference powers must be >= 0");
        padded.assign (melspec::nFft / 2, 0.0f); // §2's centred STFT: n_fft/2 zeros before the first sample
    }

    /** Appends resampled audio and computes every STFT frame that is now complete. */
    void addSamples (const std::vector<float>& y)
    {
        padded.insert (padded.end(), y.begin(), y.end());
        samples22k += y.size();
        while (paddedStart + padded.size() >= std::size_t (stftFrames) * melspec::hop + melspec::nFft
               && stftFrames < frameLimit)
            computeFrame();
        trim();
    }

    void computeFrame()
    {
        float power[layout::melBins];
        kernel.process (padded.data() + (std::size_t (stftFrames) * melspec::hop - paddedStart), power);
        const float frameMax = *std::max_element (power, power + layout::melBins);
        runningMax = std::max (runningMax, frameMax);
        const std::size_t at = normalized.size();
        normalized.resize (at + layout::melBins);
        normalizeMelFrame (power, reference(), normalized.data() + at);
        ++stftFrames;
    }

    float reference() const
    {
        if (options.normalization == StreamingMelOptions::Normalization::Fixed)
            return options.fixedPower;
        return std::max (runningMax, options.floorPower);
    }

    /** Emits the 90 Hz frames whose source frames exist (limit = frame count once the end is known). */
    void emit (MelFrames& out, int limit, int srcFrames)
    {
        while (emitted < limit
               && (srcFrames > 0 || detail::lastSourceFrameNeeded (emitted, melspec::nominalScale) < stftFrames))
        {
            const auto tap =
                detail::linearTap (emitted, melspec::nominalScale, srcFrames > 0 ? srcFrames : stftFrames + 1);
            const float* a = frameAt (tap.index);
            const float* b = tap.frac > 0.0f ? frameAt (tap.index + 1) : a;
            for (int m = 0; m < layout::melBins; ++m)
                out.values.push_back (a[m] * (1.0f - tap.frac) + b[m] * tap.frac);
            ++out.frames;
            ++emitted;
        }
    }

    const float* frameAt (int frame) const
    {
        return normalized.data() + std::size_t (frame - normalizedBase) * layout::melBins;
    }

    /** Drops audio and frames no future frame can need. */
    void trim()
    {
        const std::size_t firstNeeded = std::size_t (stftFrames) * melspec::hop;
        if (firstNeeded > paddedStart + (1u << 16))
        {
            padded.erase (padded.begin(), padded.begin() + long (firstNeeded - paddedStart));
            paddedStart = firstNeeded;
        }
        const int keepFrom = std::max (0, detail::linearTap (emitted, melspec::nominalScale, stftFrames + 1).index - 1);
        if (keepFrom - normalizedBase > 1024)
        {
            normalized.erase (normalized.begin(),
                              normalized.begin() + long (std::size_t (keepFrom - normalizedBase) * layout::melBins));
            normalizedBase = keepFrom;
        }
    }

    StreamingMelOptions options;
    StreamingResampler resampler;
    detail::MelKernel kernel;
    std::vector<float> padded;     ///< padded 22050 Hz audio from paddedStart on
    std::size_t paddedStart = 0;   ///< index in the padded signal of padded[0]
    std::size_t samples22k = 0;    ///< resampled samples received
    std::size_t fed = 0;           ///< input samples received
    int stftFrames = 0;            ///< STFT frames computed
    int frameLimit = 1 << 30;      ///< total STFT frames, once the end is known
    std::vector<float> normalized; ///< normalized, flipped STFT frames from normalizedBase on
    int normalizedBase = 0;
    int emitted = 0;
    float runningMax = 0.0f;
    std::vector<float> scratch; ///< resampled block
    bool finished = false;
};

StreamingMel::StreamingMel (const StreamingMelOptions& options) : impl (std::make_unique<Impl> (options)) {}
StreamingMel::~StreamingMel() = default;
StreamingMel::StreamingMel (StreamingMel&&) noexcept = default;
StreamingMel& StreamingMel::operator= (StreamingMel&&) noexcept = default;

void StreamingMel::push (const float* samples, std::size_t count, MelFrames& out)
{
    check (! impl->finished, "streaming mel: push() after finish(); call reset() to start a new stream");
    std::vector<float>& y = impl->scratch; // reused: no allocation per block once warmed up
    y.clear();
    impl->resampler.push (samples, count, y);
    impl->fed += count;
    impl->addSamples (y);
    impl->emit (out, 1 << 30, 0);
}

void StreamingMel::finish (MelFrames& out)
{
    if (impl->finished)
        return;
    impl->finished = true;
    std::vector<float> y;
    impl->resampler.finish (y);
    impl->frameLimit = stftFrameCount (impl->samples22k + y.size());
    y.insert (y.end(), melspec::nFft / 2, 0.0f); // trailing centred padding
    impl->addSamples (y);
    impl->emit (out, melFrameCount (impl->samples22k - melspec::nFft / 2), impl->stftFrames);
}

void StreamingMel::reset()
{
    impl = std::make_unique<Impl> (impl->options);
}

float StreamingMel::currentReference() const
{
    return impl->reference();
}

std::size_t StreamingMel::samplesFed() const
{
    return impl->fed;
}

int StreamingMel::framesEmitted() const
{
    return impl->emitted;
}

std::size_t StreamingMel::latencySamples() const
{
    const double at22k = melspec::nFft / 2 + 2 * melspec::hop;
    return std::size_t (at22k * impl->options.inputRate / layout::sampleRate) + 64;
}

} // namespace ictus
