// Mastering after the recording chain's EQ and noise: compressor, look-ahead limiter, BS.1770 loudness normalisation.
#include "synth/Mastering.h"

#include "synth/Filters.h"
#include "synth/Random.h"

#include "ictus/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>

namespace ictus::synth
{

Mastering drawMastering (uint64_t seed)
{
    Random rng (seed);
    Mastering m;
    Compressor& c = m.compressor;
    c.active = rng.chance (0.5);
    c.rms = rng.chance (0.5);
    c.thresholdDb = rng.uniform (-6, 8);
    c.ratio = rng.logUniform (1.5, 8);
    c.attackMs = rng.logUniform (1, 50);
    c.releaseMs = rng.logUniform (40, 600);
    c.kneeDb = rng.uniform (0, 6);
    c.makeupDb = rng.uniform (0, 6);
    Limiter& l = m.limiter;
    l.active = rng.chance (0.6);
    l.ceilingDb = rng.uniform (-3, -0.1);
    l.lookaheadMs = rng.uniform (1, 8);
    l.releaseMs = rng.logUniform (20, 300);
    l.driveDb = rng.uniform (0, 10);
    m.loudness = rng.chance (0.6);
    m.loudnessLufs = rng.uniform (-30, -12);
    return m;
}

namespace
{

double dbToGain (double db)
{
    return std::pow (10.0, db / 20.0);
}

/** The mean of z (the channels' mean squares summed) over the blocks that pass BS.1770's gates; 0 when none do. */
double gatedPower (const std::vector<float>& left, const std::vector<float>& right, int rate)
{
    const auto hop = std::max<std::size_t> (1, std::size_t (std::lround (0.1 * rate)));
    std::vector<double> segments; // sums of squares per 100 ms
    for (std::size_t at = 0; at + hop <= left.size(); at += hop)
    {
        double sum = 0;
        for (std::size_t i = at; i < at + hop; ++i)
            sum += double (left[i]) * left[i] + double (right[i]) * right[i];
        segments.push_back (sum);
    }
    std::vector<double> blocks;
    for (std::size_t j = 0; j + 4 <= segments.size(); ++j)
        blocks.push_back ((segments[j] + segments[j + 1] + segments[j + 2] + segments[j + 3]) / double (4 * hop));
    if (blocks.empty() && ! left.empty()) // shorter than one block: the whole
    {
        double sum = 0;
        for (std::size_t i = 0; i < left.size(); ++i)
            sum += double (left[i]) * left[i] + double (right[i]) * right[i];
        blocks.push_back (sum / double (left.size()));
    }
    auto loud = [] (double z)
    { return z > 0 ? -0.691 + 10.0 * std::log10 (z) : -std::numeric_limits<double>::infinity(); };
    auto meanAbove = [&] (double gate)
    {
        double sum = 0;
        int n = 0;
        for (double z : blocks)
            if (loud (z) > gate)
                sum += z, ++n;
        return n > 0 ? sum / n : 0.0;
    };
    const double absolute = meanAbove (-70.0);
    return absolute > 0 ? meanAbove (std::max (-70.0, loud (absolute) - 10.0)) : 0.0;
}

double peakOf (const StereoAudio& a)
{
    float peak = 0;
    for (const auto* ch : { &a.left, &a.right })
        for (float v : *ch)
            peak = std::max (peak, std::fabs (v));
    return peak;
}

void scale (StereoAudio& a, double gain)
{
    for (auto* ch : { &a.left, &a.right })
        for (float& v : *ch)
            v = float (v * gain);
}

/** BS.1770's K-weighting for a sample rate: its high shelf and high-pass, from the analogue prototypes' parameters
    (libebur128's derivation; at 48 kHz these are the standard's coefficients). */
std::array<detail::Biquad, 2> kWeighting (double rate)
{
    double f0 = 1681.974450955533, q = 0.7071752369554196, k = std::tan (detail::pi * f0 / rate);
    const double vh = std::pow (10.0, 3.999843853973347 / 20.0), vb = std::pow (vh, 0.4996667741545416);
    const detail::Biquad shelf =
        detail::Biquad::make (vh + vb * k / q + k * k, 2 * (k * k - vh), vh - vb * k / q + k * k, 1 + k / q + k * k,
                              2 * (k * k - 1), 1 - k / q + k * k);
    f0 = 38.13547087602444, q = 0.5003270373238773, k = std::tan (detail::pi * f0 / rate);
    const detail::Biquad highPass =
        detail::Biquad::make (1 + k / q + k * k, -2 * (1 + k / q + k * k), 1 + k / q + k * k, 1 + k / q + k * k,
                              2 * (k * k - 1), 1 - k / q + k * k);
    return { shelf, highPass };
}

/** The compressor's static curve: output level for an input level (dB). */
double staticCurve (double x, double threshold, double ratio, double knee)
{
    const double over = x - threshold;
    if (2 * over <= -knee)
        return x;
    if (knee > 0 && 2 * std::fabs (over) < knee)
        return x + (1 / ratio - 1) * (over + knee / 2) * (over + knee / 2) / (2 * knee);
    return threshold + over / ratio;
}

/** The minimum of x over [i, i + window) for every i (a monotonic deque). */
std::vector<double> forwardMinimum (const std::vector<double>& x, std::size_t window)
{
    std::vector<double> out (x.size());
    std::deque<std::size_t> q;
    for (std::size_t j = x.size(); j-- > 0;)
    {
        while (! q.empty() && x[q.back()] >= x[j])
            q.pop_back();
        q.push_back (j);
        while (q.front() >= j + window)
            q.pop_front();
        out[j] = x[q.front()];
    }
    return out;
}

} // namespace

double integratedLoudness (const StereoAudio& audio)
{
    check (audio.left.size() == audio.right.size() && audio.sampleRate > 0, "loudness: bad audio");
    const double rate = audio.sampleRate;
    const auto filters = kWeighting (rate);
    std::vector<float> left = audio.left, right = audio.right;
    for (auto* ch : { &left, &right })
        for (const detail::Biquad& f : filters)
            f.run (*ch);
    const double z = gatedPower (left, right, audio.sampleRate);
    return z > 0 ? -0.691 + 10.0 * std::log10 (z) : -std::numeric_limits<double>::infinity();
}

double programmeLevelDb (const StereoAudio& audio)
{
    check (audio.left.size() == audio.right.size() && audio.sampleRate > 0, "programme level: bad audio");
    const double z = gatedPower (audio.left, audio.right, audio.sampleRate);
    return z > 0 ? 10.0 * std::log10 (z / 2) : -std::numeric_limits<double>::infinity();
}

void compress (StereoAudio& audio, const Compressor& c, double thresholdDbfs)
{
    check (c.ratio >= 1 && c.attackMs > 0 && c.releaseMs > 0 && c.kneeDb >= 0,
           "compressor: ratio >= 1, attack and release > 0, knee >= 0");
    const double rate = audio.sampleRate;
    const double attack = std::exp (-1000.0 / (c.attackMs * rate)), release = std::exp (-1000.0 / (c.releaseMs * rate));
    const double window = std::exp (-1.0 / (0.01 * rate)), makeup = dbToGain (c.makeupDb);
    double power = 0, peak = 0, reduction = 0;
    for (std::size_t i = 0; i < audio.left.size(); ++i)
    {
        const double l = audio.left[i], r = audio.right[i];
        double level;
        if (c.rms)
        {
            power = window * power + (1 - window) * 0.5 * (l * l + r * r);
            level = 10.0 * std::log10 (power + 1e-20);
        }
        else
        {
            peak = std::max (std::max (std::fabs (l), std::fabs (r)), release * peak);
            level = 20.0 * std::log10 (peak + 1e-10);
        }
        const double target = level - staticCurve (level, thresholdDbfs, c.ratio, c.kneeDb);
        const double a = target > reduction ? attack : release;
        reduction = a * reduction + (1 - a) * target;
        const double gain = dbToGain (-reduction) * makeup;
        audio.left[i] = float (l * gain);
        audio.right[i] = float (r * gain);
    }
}

void limit (StereoAudio& audio, const Limiter& limiter)
{
    check (limiter.lookaheadMs > 0 && limiter.releaseMs > 0 && limiter.ceilingDb <= 0,
           "limiter: look-ahead and release > 0, ceiling <= 0 dBFS");
    const std::size_t n = audio.left.size();
    if (n == 0)
        return;
    const double ceiling = dbToGain (limiter.ceilingDb) * (1 - 1e-6);
    const auto window =
        std::max<std::size_t> (1, std::size_t (std::lround (limiter.lookaheadMs / 1000.0 * audio.sampleRate)));
    std::vector<double> needed (n);
    for (std::size_t i = 0; i < n; ++i)
    {
        const double p = std::max (std::fabs (audio.left[i]), std::fabs (audio.right[i]));
        needed[i] = p > ceiling ? ceiling / p : 1.0;
    }
    // held[j] <= needed[k] for every k in [j, j + window); the release only lowers it; the box average of the last
    // `window` values at i is then <= needed[i]: the gain is down before each peak arrives, with no delay.
    std::vector<double> held = forwardMinimum (needed, window);
    const double release = std::exp (-1000.0 / (limiter.releaseMs * audio.sampleRate));
    for (std::size_t i = 1; i < n; ++i)
        held[i] = std::min (held[i], 1.0 - (1.0 - held[i - 1]) * release);
    double sum = held[0] * double (window);
    for (std::size_t i = 0; i < n; ++i)
    {
        sum += held[i] - (i >= window ? held[i - window] : held[0]);
        const double gain = std::min (1.0, sum / double (window));
        audio.left[i] = float (audio.left[i] * gain);
        audio.right[i] = float (audio.right[i] * gain);
    }
}

void normaliseLoudness (StereoAudio& audio, double targetLufs)
{
    const double now = integratedLoudness (audio);
    if (std::isfinite (now))
        scale (audio, dbToGain (targetLufs - now));
}

bool master (StereoAudio& audio, const Mastering& m)
{
    if (peakOf (audio) <= 0)
        return m.loudness;
    if (m.compressor.active)
        compress (audio, m.compressor, programmeLevelDb (audio) + m.compressor.thresholdDb);
    if (m.loudness)
    {
        const double now = integratedLoudness (audio);
        if (! std::isfinite (now))
            return true;
        double gain = dbToGain (m.loudnessLufs - now);
        if (! m.limiter.active)
        {
            scale (audio, std::min (gain, dbToGain (-1.0) / peakOf (audio)));
            return true;
        }
        const StereoAudio source = audio;
        for (int pass = 0; pass < 8; ++pass)
        {
            audio = source;
            scale (audio, gain);
            limit (audio, m.limiter);
            const double error = m.loudnessLufs - integratedLoudness (audio);
            if (std::fabs (error) < 0.05)
                break;
            gain *= dbToGain (error);
        }
        return true;
    }
    if (m.limiter.active)
    {
        scale (audio, dbToGain (m.limiter.ceilingDb + m.limiter.driveDb) / peakOf (audio));
        limit (audio, m.limiter);
    }
    return false;
}

} // namespace ictus::synth
