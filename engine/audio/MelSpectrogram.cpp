#include "audio/MelSpectrogram.h"

#include "audio/AudioDecoder.h"
#include "audio/MelKernel.h"
#include "audio/Resampler.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cstdint>
#include <cmath>

namespace ictus
{

namespace
{
/** librosa.hz_to_mel with htk=False (Slaney: linear below 1 kHz, logarithmic above). */
double hzToMel (double hz)
{
    const double fSp = 200.0 / 3.0, minLogHz = 1000.0, minLogMel = minLogHz / fSp, logStep = std::log (6.4) / 27.0;
    return hz >= minLogHz ? minLogMel + std::log (hz / minLogHz) / logStep : hz / fSp;
}

/** librosa.mel_to_hz with htk=False. */
double melToHz (double mel)
{
    const double fSp = 200.0 / 3.0, minLogHz = 1000.0, minLogMel = minLogHz / fSp, logStep = std::log (6.4) / 27.0;
    return mel >= minLogMel ? minLogHz * std::exp (logStep * (mel - minLogMel)) : fSp * mel;
}

std::vector<float> buildFilterbank()
{
    const int bands = layout::melBins, bins = melspec::fftBins;
    const double sr = layout::sampleRate, fMax = sr / 2.0;
    std::vector<double> melF (std::size_t (bands + 2));
    const double lo = hzToMel (0.0), hi = hzToMel (fMax);
    for (int i = 0; i < bands + 2; ++i)
        melF[std::size_t (i)] = melToHz (lo + (hi - lo) * i / (bands + 1));
    std::vector<float> weights (std::size_t (bands) * std::size_t (bins), 0.0f);
    for (int m = 0; m < bands; ++m)
    {
        const double f0 = melF[std::size_t (m)], f1 = melF[std::size_t (m + 1)], f2 = melF[std::size_t (m + 2)];
        const double enorm = 2.0 / (f2 - f0);
        for (int k = 0; k < bins; ++k)
        {
            const double f = sr / 2.0 * k / (bins - 1);
            const double w = std::max (0.0, std::min ((f - f0) / (f1 - f0), (f2 - f) / (f2 - f1)));
            weights[std::size_t (m) * std::size_t (bins) + std::size_t (k)] = float (w * enorm);
        }
    }
    return weights;
}
} // namespace

float MelPower::maxValue() const
{
    return values.empty() ? 0.0f : *std::max_element (values.begin(), values.end());
}

int stftFrameCount (std::size_t samples)
{
    return 1 + int (samples / std::size_t (melspec::hop));
}

int melFrameCount (std::size_t samples)
{
    return int (double (samples) / double (layout::sampleRate) * double (layout::melFps));
}

const std::vector<float>& slaneyMelFilterbank()
{
    static const std::vector<float> weights = buildFilterbank();
    return weights;
}

MelPower melPower (const std::vector<float>& samples22k)
{
    const std::size_t half = melspec::nFft / 2;
    std::vector<float> padded (samples22k.size() + 2 * half, 0.0f);
    std::copy (samples22k.begin(), samples22k.end(), padded.begin() + long (half));
    MelPower power;
    power.frames = stftFrameCount (samples22k.size());
    power.values.resize (std::size_t (power.frames) * layout::melBins);
    detail::MelKernel kernel;
    for (int t = 0; t < power.frames; ++t)
        kernel.process (padded.data() + std::size_t (t) * melspec::hop,
                        power.values.data() + std::size_t (t) * layout::melBins);
    return power;
}

void normalizeMelFrame (const float* power, float refPower, float* out)
{
    const double refDb = 10.0 * std::log10 (std::max (double (refPower), melspec::amin));
    for (int m = 0; m < layout::melBins; ++m)
    {
        const double db = 10.0 * std::log10 (std::max (double (power[m]), melspec::amin)) - refDb;
        const double clipped = std::clamp (db, -melspec::topDb, 0.0);
        out[layout::melBins - 1 - m] = float (std::abs (clipped + melspec::topDb) / melspec::topDb);
    }
}

std::vector<float> normalizeMel (const MelPower& power, float refPower)
{
    std::vector<float> out (power.values.size());
    for (int t = 0; t < power.frames; ++t)
        normalizeMelFrame (power.values.data() + std::size_t (t) * layout::melBins, refPower,
                           out.data() + std::size_t (t) * layout::melBins);
    return out;
}

MelFrames resizeFrames (const std::vector<float>& normalized, int srcFrames, int dstFrames)
{
    check (srcFrames > 0 && dstFrames > 0, "mel: resize needs at least one source and one destination frame");
    check (normalized.size() == std::size_t (srcFrames) * layout::melBins, "mel: resize input size mismatch");
    const double scale = 1.0 / (double (dstFrames) / double (srcFrames));
    MelFrames mel;
    mel.frames = dstFrames;
    mel.values.resize (std::size_t (dstFrames) * layout::melBins);
    for (int dx = 0; dx < dstFrames; ++dx)
    {
        const auto tap = detail::linearTap (dx, scale, srcFrames);
        const float* a = normalized.data() + std::size_t (tap.index) * layout::melBins;
        const float* b = tap.frac > 0.0f ? a + layout::melBins : a;
        float* out = mel.values.data() + std::size_t (dx) * layout::melBins;
        for (int m = 0; m < layout::melBins; ++m)
            out[m] = a[m] * (1.0f - tap.frac) + b[m] * tap.frac;
    }
    return mel;
}

MelFrames melSpectrogram (const std::vector<float>& samples22k)
{
    const int t90 = melFrameCount (samples22k.size());
    if (t90 < 1)
        throw Error ("mel: audio too short for one 90 Hz frame (expected at least 245 samples at 22050 Hz, got "
                     + std::to_string (samples22k.size()) + ")");
    const MelPower power = melPower (samples22k);
    return resizeFrames (normalizeMel (power, power.maxValue()), power.frames, t90);
}

MelFrames melFromSamples (const std::vector<float>& mono, int sampleRate)
{
    return melSpectrogram (resample (mono, sampleRate, layout::sampleRate));
}

std::vector<float> loadExcerptForMel (const std::string& path, double startSeconds, double durationSeconds)
{
    AudioReader reader (path);
    const auto rate = double (reader.sampleRate());
    reader.skip (std::size_t (std::llround (std::max (0.0, startSeconds) * rate)));
    const auto wanted = durationSeconds > 0.0 ? std::size_t (std::llround (durationSeconds * rate)) : SIZE_MAX;
    StreamingResampler resampler (reader.sampleRate(), layout::sampleRate);
    std::vector<float> block, mono, y;
    for (std::size_t taken = 0; taken < wanted && reader.read (block);)
    {
        mixBlockToMono (block, reader.channels(), mono);
        const std::size_t n = std::min (mono.size(), wanted - taken);
        resampler.push (mono.data(), n, y);
        taken += n;
    }
    if (reader.framesRead() == 0)
        throw Error (path, "contains no audio samples (zero-length audio)");
    resampler.finish (y);
    return y;
}

std::vector<float> loadForMel (const std::string& path, double maxSeconds)
{
    if (maxSeconds <= 0.0)
        return loadExcerptForMel (path, 0.0, 0.0);
    // A little more than asked, so that the resampler's filter sees the audio after the cut, as when it resamples
    // the whole file and the result is cut.
    auto y = loadExcerptForMel (path, 0.0, maxSeconds + 0.1);
    y.resize (std::min (y.size(), std::size_t (maxSeconds * layout::sampleRate)));
    return y;
}

MelFrames melFromFile (const std::string& path, double maxSeconds)
{
    const std::vector<float> y = loadForMel (path, maxSeconds);
    if (melFrameCount (y.size()) < 1)
        throw Error (path, "audio too short for one 90 Hz mel frame", "at least 1/90 s",
                     std::to_string (y.size()) + " samples at 22050 Hz");
    return melSpectrogram (y);
}

} // namespace ictus
