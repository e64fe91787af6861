#include "CaptureTimeline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ictus
{

static bool isSilent (const float* samples, int n) noexcept
{
    for (int i = 0; i < n; ++i)
        if (std::abs (samples[i]) > 1.0e-6f)
            return false;
    return true;
}

double CaptureTimeline::segmentEndSeconds() const
{
    return seg.originSeconds + double (seg.hostCount) / seg.hostRate;
}

void CaptureTimeline::file (const CaptureBlock& block, const float* samples)
{
    const auto& pos = block.position;
    if (block.numSamples <= 0 || pos.sampleRate <= 0.0)
        return;
    std::lock_guard<std::mutex> guard (lock);
    ++revisions;
    const bool positioned = pos.hasTime && pos.playing;
    if (positioned)
    {
        const double start = pos.seconds();
        const bool continuous = seg.active && seg.positioned && seg.hostRate == pos.sampleRate
                                && std::abs (start - segmentEndSeconds()) * pos.sampleRate < 1.5;
        if (! continuous)
            startSegment (std::max (0.0, start), pos.sampleRate, true);
        tempo.add (start, block.numSamples / pos.sampleRate, pos);
    }
    else
    {
        if (pos.hasTime && isSilent (samples, block.numSamples))
            return; // a stopped host's silence is not music
        if (! seg.active || seg.hostRate != pos.sampleRate || seg.positioned)
            startSegment (seg.active ? segmentEndSeconds() : double (furthest) / rate, pos.sampleRate, false);
    }
    lastAudioMs = juce::Time::getMillisecondCounterHiRes();
    appendFiltered (samples, block.numSamples);
    produceOutputs();
    received = std::max (
        received, std::min<std::int64_t> (maxSamples, (std::int64_t) std::floor (segmentEndSeconds() * rate + 1.0e-6)));
}

void CaptureTimeline::startSegment (double originSeconds, double hostRate, bool positioned)
{
    seg.active = true;
    seg.positioned = positioned;
    seg.originSeconds = originSeconds;
    seg.hostRate = hostRate;
    seg.hostCount = 0;
    seg.nextOutput = (std::int64_t) std::ceil (originSeconds * rate - 1.0e-9);
    seg.warmupEnd = seg.nextOutput + 2 * hop;
    seg.pending.clear();
    seg.pendingStart = 0;
    const double cutoff = std::min (10000.0, 0.45 * hostRate);
    // Two Butterworth biquads delay low frequencies by 2 * sqrt(2) / (2 pi cutoff) s: read that much later.
    seg.filterDelay = hostRate > rate * 1.05
                          ? 2.0 * std::sqrt (2.0) / (2.0 * juce::MathConstants<double>::pi * cutoff) * hostRate
                          : 0.0;
    for (auto& f : seg.lowpass)
    {
        f.setCoefficients (juce::IIRCoefficients::makeLowPass (hostRate, cutoff, 0.7071));
        f.reset();
    }
}

void CaptureTimeline::appendFiltered (const float* samples, int n)
{
    const auto first = seg.pending.size();
    seg.pending.insert (seg.pending.end(), samples, samples + n);
    if (seg.hostRate > rate * 1.05)
        for (auto& f : seg.lowpass)
            f.processSamples (seg.pending.data() + first, n);
    seg.hostCount += n;
}

/** Cubic (Catmull-Rom) interpolation between b and c at fraction t. */
static float cubic (float a, float b, float c, float d, float t) noexcept
{
    return b + 0.5f * t * (c - a + t * (2.0f * a - 5.0f * b + 4.0f * c - d + t * (3.0f * (b - c) + d - a)));
}

void CaptureTimeline::produceOutputs()
{
    const auto available = seg.pendingStart + std::int64_t (seg.pending.size());
    const double delay = seg.filterDelay;
    auto at = [this] (std::int64_t i)
    {
        i = std::clamp<std::int64_t> (i - seg.pendingStart, 0, std::int64_t (seg.pending.size()) - 1);
        return seg.pending[std::size_t (i)];
    };
    for (;; ++seg.nextOutput)
    {
        const double p = (double (seg.nextOutput) / rate - seg.originSeconds) * seg.hostRate + delay;
        const auto i = (std::int64_t) std::floor (p);
        if (i + 2 >= available)
            break;
        const float t = float (p - double (i));
        writeSample (seg.nextOutput, cubic (at (i - 1), at (i), at (i + 1), at (i + 2), t));
    }
    const double p = (double (seg.nextOutput) / rate - seg.originSeconds) * seg.hostRate;
    const auto keepFrom = std::max<std::int64_t> (seg.pendingStart, (std::int64_t) std::floor (p) - 2);
    const auto erase = std::min<std::int64_t> (keepFrom - seg.pendingStart, std::int64_t (seg.pending.size()));
    if (erase > 4096)
    {
        seg.pending.erase (seg.pending.begin(), seg.pending.begin() + erase);
        seg.pendingStart += erase;
    }
}

void CaptureTimeline::writeSample (std::int64_t k, float value)
{
    if (k < 0 || k >= maxSamples)
    {
        ++dropped;
        return;
    }
    if (std::size_t (k) >= audio.size())
        resizeStorage (std::size_t (std::min<std::int64_t> (
            maxSamples, std::max<std::int64_t> (k + 1, std::int64_t (audio.size()) * 3 / 2 + rate * 10))));
    const auto h = std::size_t (k / hop);
    float& slot = audio[std::size_t (k)];
    // Before the furthest audio, a place never captured read as silence (a jump forward left it): audio filed there
    // first is a change too.
    if (k >= seg.warmupEnd && k < furthest && std::abs (value - slot) > 0.01f + 0.05f * std::abs (slot))
        changedFrom = changedFrom < 0 ? k : std::min (changedFrom, k);
    slot = value;
    covered[h] = 1;
    const bool hopStarts = k % hop == 0; // a hop written again from its start forgets its old envelope
    hopLow[h] = hopStarts ? value : std::min (hopLow[h], value);
    hopHigh[h] = hopStarts ? value : std::max (hopHigh[h], value);
    furthest = std::max (furthest, k + 1);
}

void CaptureTimeline::resizeStorage (std::size_t samples)
{
    audio.resize (samples, 0.0f);
    covered.resize (samples / hop + 1, 0);
    hopLow.resize (covered.size(), 0.0f);
    hopHigh.resize (covered.size(), 0.0f);
}

void CaptureTimeline::rebuildEnvelope()
{
    hopLow.assign (covered.size(), 0.0f);
    hopHigh.assign (covered.size(), 0.0f);
    for (std::size_t i = 0; i < audio.size(); ++i)
    {
        hopLow[i / hop] = std::min (hopLow[i / hop], audio[i]);
        hopHigh[i / hop] = std::max (hopHigh[i / hop], audio[i]);
    }
}

void CaptureTimeline::overview (double fromSeconds, double toSeconds, std::vector<float>& lows,
                                std::vector<float>& highs) const
{
    const auto buckets = lows.size();
    highs.assign (buckets, 0.0f);
    std::fill (lows.begin(), lows.end(), 0.0f);
    if (buckets == 0 || toSeconds <= fromSeconds)
        return;
    const double hopsPerSecond = double (rate) / hop,
                 perBucket = (toSeconds - fromSeconds) * hopsPerSecond / double (buckets);
    std::lock_guard<std::mutex> guard (lock);
    const auto hops = std::int64_t (std::min (hopLow.size(), std::size_t ((furthest + hop - 1) / hop)));
    for (std::size_t b = 0; b < buckets; ++b)
    {
        const double start = fromSeconds * hopsPerSecond + double (b) * perBucket;
        const auto first = std::max<std::int64_t> (0, (std::int64_t) std::floor (start));
        const auto last = std::min<std::int64_t> (
            hops, std::max<std::int64_t> (first + 1, (std::int64_t) std::ceil (start + perBucket)));
        for (auto h = first; h < last; ++h)
        {
            lows[b] = std::min (lows[b], hopLow[std::size_t (h)]);
            highs[b] = std::max (highs[b], hopHigh[std::size_t (h)]);
        }
    }
}

std::int64_t CaptureTimeline::end() const
{
    std::lock_guard<std::mutex> guard (lock);
    return endLocked();
}

std::int64_t CaptureTimeline::endLocked() const
{
    // Includes the last input samples the interpolator holds back until the next block (or forever, when the
    // music stops): they have arrived; their output samples read as silence until written.
    return std::max (furthest, received);
}

std::int64_t CaptureTimeline::takeChangedFrom()
{
    std::lock_guard<std::mutex> guard (lock);
    return std::exchange (changedFrom, -1);
}

bool CaptureTimeline::hasChanged() const
{
    std::lock_guard<std::mutex> guard (lock);
    return changedFrom >= 0;
}

std::uint64_t CaptureTimeline::revision() const
{
    std::lock_guard<std::mutex> guard (lock);
    return revisions;
}

double CaptureTimeline::secondsSinceAudio() const
{
    std::lock_guard<std::mutex> guard (lock);
    return lastAudioMs < 0.0 ? std::numeric_limits<double>::infinity()
                             : (juce::Time::getMillisecondCounterHiRes() - lastAudioMs) / 1000.0;
}

std::int64_t CaptureTimeline::overflowed() const
{
    std::lock_guard<std::mutex> guard (lock);
    return dropped;
}

BeatGrid CaptureTimeline::hostBeats (double fromSeconds, double toSeconds) const
{
    std::lock_guard<std::mutex> guard (lock);
    return tempo.beats (fromSeconds, toSeconds);
}

std::vector<float> CaptureTimeline::copy (std::int64_t start, std::int64_t count) const
{
    std::vector<float> out (std::size_t (std::max<std::int64_t> (count, 0)), 0.0f);
    std::lock_guard<std::mutex> guard (lock);
    for (std::int64_t i = std::max<std::int64_t> (start, 0); i < start + count && i < furthest; ++i)
        out[std::size_t (i - start)] = audio[std::size_t (i)];
    return out;
}

void CaptureTimeline::clear()
{
    std::lock_guard<std::mutex> guard (lock);
    audio.clear();
    covered.clear();
    hopLow.clear();
    hopHigh.clear();
    seg.active = false;
    seg.pending.clear();
    tempo.clear();
    furthest = received = 0;
    changedFrom = -1;
    lastAudioMs = -1.0;
    ++revisions;
}

static constexpr juce::int32 cacheMagic = 0x49435443; // "ICTC"

/** Reads the tempo map that follows the audio in a cache file; true with none when the file ends with the audio. */
static bool readTempoTrailer (juce::InputStream& in, std::int64_t audioEnd, std::vector<double>& numbers)
{
    const auto left = in.getTotalLength() - audioEnd;
    if (left == 0)
        return true; // written before the tempo map was kept
    const auto count = left >= 8 ? in.readInt64() : -1;
    if (count < 0 || count > left / 8 || left != 8 + count * 8)
        return false;
    numbers.resize (std::size_t (count));
    for (auto& x : numbers)
        x = in.readDouble();
    return true;
}

bool CaptureTimeline::save (const juce::File& file) const
{
    std::lock_guard<std::mutex> guard (lock);
    file.getParentDirectory().createDirectory();
    juce::TemporaryFile temp (file);
    {
        juce::FileOutputStream out (temp.getFile());
        if (! out.openedOk())
            return false;
        out.writeInt (cacheMagic);
        out.writeInt (rate);
        const auto length = endLocked();
        const auto hops = std::size_t (length / hop + (length > 0 ? 1 : 0));
        std::vector<float> tail (std::size_t (length - furthest), 0.0f);
        std::vector<std::uint8_t> flags (covered.begin(),
                                         covered.begin() + std::ptrdiff_t (std::min (hops, covered.size())));
        flags.resize (hops, 1);
        out.writeInt64 (length);
        if (furthest > 0) // an empty vector's data() may be null, which write() must not be given
            out.write (audio.data(), std::size_t (furthest) * sizeof (float));
        if (! tail.empty())
            out.write (tail.data(), tail.size() * sizeof (float));
        if (! flags.empty())
            out.write (flags.data(), flags.size());
        const auto tempoNumbers = tempo.serialized(); // a trailer, so that files without one still load
        out.writeInt64 (std::int64_t (tempoNumbers.size()));
        for (const auto x : tempoNumbers)
            out.writeDouble (x);
        out.flush();
        if (out.getStatus().failed())
            return false;
    }
    return temp.overwriteTargetFileWithTemporary();
}

bool CaptureTimeline::load (const juce::File& file)
{
    juce::FileInputStream in (file);
    if (! in.openedOk() || in.readInt() != cacheMagic || in.readInt() != rate)
        return false;
    const auto length = in.readInt64();
    if (length < 0 || length > maxSamples) // before any size is computed from it
        return false;
    const auto hops = std::size_t (length / hop + (length > 0 ? 1 : 0));
    const auto audioEnd = 16 + length * 4 + std::int64_t (hops);
    if (in.getTotalLength() < audioEnd)
        return false;
    std::vector<float> a (static_cast<std::size_t> (length));
    std::vector<std::uint8_t> c (hops);
    in.read (a.data(), int (a.size() * sizeof (float)));
    in.read (c.data(), int (c.size()));
    std::vector<double> tempoNumbers;
    if (! readTempoTrailer (in, audioEnd, tempoNumbers))
        return false;
    std::lock_guard<std::mutex> guard (lock);
    audio = std::move (a);
    covered = std::move (c);
    rebuildEnvelope();
    furthest = received = length;
    tempo.clear();
    tempo.restore (tempoNumbers); // a map that does not make sense is dropped, the audio kept
    seg.active = false;
    seg.pending.clear();
    ++revisions;
    return true;
}

} // namespace ictus
