// The recording room: a synthetic true-stereo impulse response (direct sound, early reflections, a late tail decaying
// per band) drawn per clip, applied by FFT overlap-add convolution (libavutil's av_tx real DFT).
#include "synth/Room.h"

#include "synth/Filters.h"
#include "synth/Random.h"

#include "ictus/Error.h"

extern "C"
{
#include <libavutil/mem.h>
#include <libavutil/tx.h>
}

#include <algorithm>
#include <cmath>
#include <memory>

namespace ictus::synth
{

Room drawRoom (uint64_t seed)
{
    Random rng (seed);
    Room r;
    r.seed = rng.next();
    if (rng.chance (0.2))
        return r; // dry
    const double mid = rng.logUniform (0.2, 3.0);
    r.rt60 = { std::min (3.5, mid * rng.uniform (1.0, 1.4)), mid, std::max (0.1, mid * rng.uniform (0.45, 0.9)) };
    r.preDelayMs = rng.uniform (0.3, 1.0) * (4.0 + 12.0 * mid);
    r.drrDb = rng.uniform (-6.0, 10.0);
    r.reflections = rng.integer (3, 8);
    return r;
}

std::vector<float> RoomResponse::centred (int c) const
{
    std::vector<float> sum = own[std::size_t (c)];
    const auto& other = cross[std::size_t (c)];
    sum.resize (std::max (sum.size(), other.size()), 0.0f);
    for (std::size_t i = 0; i < other.size(); ++i)
        sum[i] += other[i];
    return sum;
}

namespace
{

constexpr double ln1000 = 6.907755278982137; // amplitude exp(-ln1000 t / RT60): energy -60 dB at RT60

double energy (const std::vector<float>& x)
{
    double e = 0;
    for (float v : x)
        e += double (v) * v;
    return e;
}

/** One channel's late tail from `start` on: three bands of noise, each with its own exponential decay. */
std::vector<float> lateTail (const Room& room, int rate, std::size_t start, std::size_t length, Random& rng)
{
    std::vector<float> white (length - start);
    for (float& v : white)
        v = float (rng.normal());
    std::array<std::vector<float>, 3> bands { white, white, white };
    detail::linkwitzRiley (bands[0], roomCrossoverHz[0], rate, false, 8);
    detail::linkwitzRiley (bands[1], roomCrossoverHz[1], rate, false, 8);
    detail::linkwitzRiley (bands[1], roomCrossoverHz[0], rate, true, 8);
    detail::linkwitzRiley (bands[2], roomCrossoverHz[1], rate, true, 8);
    std::vector<float> tail (length, 0.0f);
    const std::size_t fade = std::min (white.size() / 10, std::size_t (0.02 * rate)); // at -85 dB and below: no click
    for (std::size_t i = 0; i < white.size(); ++i)
    {
        const double t = double (i) / rate;
        double v = 0;
        for (std::size_t b = 0; b < 3; ++b)
            v += bands[b][i] * std::exp (-ln1000 * t / room.rt60[b]);
        const double onset = 1.0 - std::exp (-t / 0.01);
        const std::size_t left = white.size() - i;
        const double out = left < fade ? std::sin (0.5 * detail::pi * double (left) / double (fade)) : 1.0;
        tail[start + i] = float (v * onset * out * out);
    }
    return tail;
}

/** One channel's early reflections: softened impulses 5-80 ms after the direct sound (not before the pre-delay). */
std::vector<float> earlyReflections (const Room& room, int rate, std::size_t length, Random& rng)
{
    std::vector<float> early (length, 0.0f);
    const double lo = std::max (0.005, room.preDelayMs / 1000.0), hi = std::max (lo + 0.005, 0.08);
    for (int k = 0; k < room.reflections; ++k)
    {
        const double time = rng.uniform (lo, hi);
        const double gain = rng.uniform (0.3, 1.0) * std::exp (-ln1000 * time / room.rt60[1]);
        const auto i = std::size_t (std::lround (time * rate));
        if (i >= 1 && i + 1 < length)
        {
            early[i - 1] += float (0.25 * gain);
            early[i] += float (0.5 * gain);
            early[i + 1] += float (0.25 * gain);
        }
    }
    return early;
}

struct AvFree
{
    void operator() (float* p) const { av_free (p); }
};
using AvBuffer = std::unique_ptr<float, AvFree>;

AvBuffer allocate (std::size_t floats)
{
    AvBuffer p (static_cast<float*> (av_mallocz (sizeof (float) * floats)));
    check (p != nullptr, "room: out of memory for the convolution");
    return p;
}

/** One real DFT of n points (forward: n reals to n/2+1 complex; inverse: back, scaled by 1/n). */
class Rdft
{
public:
    Rdft (int n, bool inverse)
    {
        const float scale = inverse ? 1.0f / float (n) : 1.0f;
        if (av_tx_init (&ctx, &fn, AV_TX_FLOAT_RDFT, inverse ? 1 : 0, n, &scale, 0) < 0)
            throw Error ("room: av_tx_init (float RDFT " + std::to_string (n) + ") failed");
    }
    ~Rdft() { av_tx_uninit (&ctx); }
    Rdft (const Rdft&) = delete;
    Rdft& operator= (const Rdft&) = delete;

    /** Transforms in to out (an inverse transform overwrites in). */
    void operator() (float* out, float* in) const { fn (ctx, out, in, sizeof (float)); }

private:
    AVTXContext* ctx = nullptr;
    av_tx_fn fn = nullptr;
};

/** One path of a convolution: input `input` filtered by `kernel` adds into output `output`. */
struct Term
{
    std::size_t input, output;
    const std::vector<float>* kernel;
};

/** outputs[o] (length samples each) = the sum over the terms into o of input * kernel, by uniformly partitioned
    overlap-add: the kernels cut into partitions of P samples (a power of two >= the longest kernel, at most 2^16:
    libavutil 5.1's real DFT is fast up to 2^18 points and falls back to a naive one above), blocks of P input samples,
    each block's spectrum kept for as many blocks as there are partitions, one inverse DFT of 2 P per output block. */
std::vector<std::vector<float>> convolveTerms (const std::vector<const std::vector<float>*>& inputs,
                                               const std::vector<Term>& terms, std::size_t outputs, std::size_t length)
{
    std::size_t m = 1, n = 0;
    for (const Term& t : terms)
        m = std::max (m, t.kernel->size());
    for (const auto* x : inputs)
        n = std::max (n, x->size());
    std::vector<std::vector<float>> out (outputs, std::vector<float> (length, 0.0f));
    if (n == 0)
        return out;
    std::size_t part = 256;
    while (part < m && part < (std::size_t (1) << 16))
        part *= 2;
    const std::size_t size = 2 * part, bins = part + 1, parts = (m + part - 1) / part;
    const Rdft forward (int (size), false), inverse (int (size), true);
    AvBuffer time = allocate (size + 16);
    auto spectrum = [&] { return allocate (2 * bins + 16); };

    std::vector<AvBuffer> kernels, history, sums; // kernels[t * parts + p], history[i * parts + block % parts]
    for (const Term& t : terms)
        for (std::size_t p = 0; p < parts; ++p)
        {
            std::fill (time.get(), time.get() + size, 0.0f);
            if (p * part < t.kernel->size())
                std::copy (t.kernel->begin() + long (p * part),
                           t.kernel->begin() + long (std::min (t.kernel->size(), (p + 1) * part)), time.get());
            kernels.push_back (spectrum());
            forward (kernels.back().get(), time.get());
        }
    for (std::size_t k = 0; k < inputs.size() * parts; ++k)
        history.push_back (spectrum());
    for (std::size_t o = 0; o < outputs; ++o)
        sums.push_back (spectrum());

    for (std::size_t block = 0; block * part < length; ++block)
    {
        const std::size_t at = block * part;
        for (std::size_t i = 0; i < inputs.size(); ++i)
        {
            const std::vector<float>& x = *inputs[i];
            float* slot = history[i * parts + block % parts].get();
            if (at >= x.size())
            {
                std::fill (slot, slot + 2 * bins, 0.0f);
                continue;
            }
            std::fill (time.get(), time.get() + size, 0.0f);
            std::copy (x.begin() + long (at), x.begin() + long (std::min (x.size(), at + part)), time.get());
            forward (slot, time.get());
        }
        for (auto& s : sums)
            std::fill (s.get(), s.get() + 2 * bins, 0.0f);
        for (std::size_t t = 0; t < terms.size(); ++t)
            for (std::size_t p = 0; p < parts && p <= block; ++p)
            {
                const float* a = history[terms[t].input * parts + (block - p) % parts].get();
                const float* b = kernels[t * parts + p].get();
                float* s = sums[terms[t].output].get();
                for (std::size_t j = 0; j < 2 * bins; j += 2)
                {
                    s[j] += a[j] * b[j] - a[j + 1] * b[j + 1];
                    s[j + 1] += a[j] * b[j + 1] + a[j + 1] * b[j];
                }
            }
        for (std::size_t o = 0; o < outputs; ++o)
        {
            inverse (time.get(), sums[o].get());
            for (std::size_t j = 0; j < size && at + j < length; ++j)
                out[o][at + j] += time.get()[j];
        }
    }
    return out;
}

} // namespace

RoomResponse roomResponse (const Room& room, int sampleRate)
{
    RoomResponse r;
    r.sampleRate = sampleRate;
    if (room.dry())
        return r;
    check (sampleRate > 0, "room: the sample rate must be positive");
    for (double t : room.rt60)
        check (t > 0 && t <= 20, "room: every band's RT60 must be in (0, 20] s, got " + std::to_string (t));
    check (room.preDelayMs >= 0 && room.preDelayMs < 500, "room: the pre-delay must be in [0, 500) ms");
    const double longest = *std::max_element (room.rt60.begin(), room.rt60.end());
    const auto start = std::size_t (std::lround (room.preDelayMs / 1000.0 * sampleRate));
    const auto length =
        std::max (start + 2, std::size_t (std::ceil ((room.preDelayMs / 1000.0 + 1.5 * longest) * sampleRate)));

    Random rng (room.seed);
    std::array<std::vector<float>, 2> early, tail;
    double earlyEnergy = 0, tailEnergy = 0;
    for (std::size_t c = 0; c < 2; ++c)
    {
        Random tailRng = rng.fork (c + 1);
        tail[c] = lateTail (room, sampleRate, start, length, tailRng);
        early[c] = earlyReflections (room, sampleRate, length, rng);
        earlyEnergy += 0.5 * energy (early[c]);
        tailEnergy += 0.5 * energy (tail[c]);
    }
    // The reverberant energy against the direct sound's (1): a share for the reflections, less in longer rooms.
    const double reverberant = std::pow (10.0, -room.drrDb / 10.0), share = 1.0 / (1.0 + 2.0 * room.rt60[1]);
    const double earlyGain = earlyEnergy > 0 ? std::sqrt (share * reverberant / earlyEnergy) : 0.0;
    const double tailGain =
        std::sqrt ((earlyEnergy > 0 ? 1.0 - share : 1.0) * reverberant / std::max (tailEnergy, 1e-30));
    for (std::size_t c = 0; c < 2; ++c)
    {
        r.own[c].resize (length);
        r.cross[c].resize (length);
        for (std::size_t i = 0; i < length; ++i)
        {
            r.own[c][i] = float (earlyGain * early[c][i] + 0.5 * tailGain * tail[c][i]);
            r.cross[c][i] = float (0.5 * tailGain * tail[c][i]);
        }
        r.own[c][0] += 1.0f;
    }
    return r;
}

void applyRoom (std::vector<float>& left, std::vector<float>& right, const Room& room, int sampleRate)
{
    if (room.dry())
        return;
    check (left.size() == right.size(), "room: the channels differ in length");
    const RoomResponse r = roomResponse (room, sampleRate);
    auto out = convolveTerms (
        { &left, &right }, { { 0, 0, &r.own[0] }, { 1, 0, &r.cross[0] }, { 1, 1, &r.own[1] }, { 0, 1, &r.cross[1] } },
        2, left.size());
    left = std::move (out[0]);
    right = std::move (out[1]);
}

std::vector<float> convolve (const std::vector<float>& x, const std::vector<float>& h)
{
    if (x.empty() || h.empty())
        return {};
    return convolveTerms ({ &x }, { { 0, 0, &h } }, 1, x.size() + h.size() - 1).front();
}

} // namespace ictus::synth
