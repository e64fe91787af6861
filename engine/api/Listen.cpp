// Conductor::listen: the music of a request's excerpt, from a file or from samples in memory.
#include "ictus/Conductor.h"

#include "api/RequestRules.h"
#include "audio/MelSpectrogram.h"
#include "audio/Resampler.h"
#include "models/MusicEncoder.h"
#include "core/Format.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cmath>

namespace ictus
{

namespace
{
Music musicOf (const std::vector<float>& y22k, double start, const std::string& source)
{
    if (y22k.empty() && start > 0.0)
        throw Error (source,
                     "nothing to conduct: the audio ends before the excerpt's start, " + formatNumber (start) + " s");
    const double seconds = y22k.size() / double (layout::sampleRate);
    const auto fewest = MusicEncoderImpl::minFrames; // the music encoder's convolutions' reach
    if (melFrameCount (y22k.size()) < fewest)
        throw Error (source, "too short to conduct: " + formatNumber (seconds, 3) + " s of audio"
                                 + (start > 0.0 ? " from " + formatNumber (start) + " s" : std::string())
                                 + " (at least " + formatNumber (double (fewest) / layout::melFps, 2) + " s)");
    return { melSpectrogram (y22k), start, seconds };
}

/** A decoded file's samples, all numbers (a float file may hold NaN or infinities), at 22.05 kHz. */
const std::vector<float>& finite (const std::vector<float>& y22k, double start, const std::string& source)
{
    for (std::size_t i = 0; i < y22k.size(); ++i)
        if (! std::isfinite (y22k[i]))
            throw Error (source, "the audio holds samples that are not numbers (NaN or infinite), the first at "
                                     + formatNumber (start + double (i) / layout::sampleRate, 3) + " s");
    return y22k;
}
} // namespace

Music Conductor::listen (const std::string& audioPath, const Request& request)
{
    validateExcerpt (request);
    return musicOf (finite (loadExcerptForMel (audioPath, request.start, request.duration), request.start, audioPath),
                    request.start, audioPath);
}

Music Conductor::listen (const std::vector<float>& samples, double sampleRate, const Request& request)
{
    validateExcerpt (request);
    const int rate = int (std::lround (sampleRate));
    check (rate > 0 && std::abs (sampleRate - rate) < 1e-9,
           "generate: the sample rate must be a positive whole number of Hz, got " + formatNumber (sampleRate));
    // cut at the samples' own rate, as a file's excerpt is (loadExcerptForMel)
    const auto first = std::min (samples.size(), std::size_t (std::llround (request.start * rate)));
    const auto count = request.duration > 0.0 ? std::size_t (std::llround (request.duration * rate)) : samples.size();
    const std::vector<float> excerpt (samples.begin() + std::ptrdiff_t (first),
                                      samples.begin()
                                          + std::ptrdiff_t (first + std::min (count, samples.size() - first)));
    for (float v : excerpt)
        check (std::isfinite (v), "generate: the samples contain NaN or infinite values");
    return musicOf (rate == layout::sampleRate ? excerpt : resample (excerpt, rate), request.start, "samples");
}

} // namespace ictus
