#include "audio/Resampler.h"

#include "ictus/Error.h"

#include <cmath>
#include <string>

extern "C"
{
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libavutil/samplefmt.h>
#include <libswresample/swresample.h>
}

namespace ictus
{

namespace
{
constexpr int minRate = 1000;
constexpr int maxRate = 768000;

void checkRates (int fromRate, int toRate)
{
    auto ok = [] (int r) { return r >= minRate && r <= maxRate; };
    if (! ok (fromRate) || ! ok (toRate))
        throw Error ("resampler: sample rate out of range (expected 1000..768000 Hz, got " + std::to_string (fromRate)
                     + " -> " + std::to_string (toRate) + " Hz)");
}

/** A mono float soxr resampler: 20-bit precision, passband end 0.913 (soxr's HQ recipe, librosa's soxr_hq). */
SwrContext* makeContext (int fromRate, int toRate)
{
    AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
    SwrContext* swr = nullptr;
    if (swr_alloc_set_opts2 (&swr, &mono, AV_SAMPLE_FMT_FLT, toRate, &mono, AV_SAMPLE_FMT_FLT, fromRate, 0, nullptr)
        < 0)
        throw Error ("resampler: swr_alloc_set_opts2 failed");
    av_opt_set (swr, "resampler", "soxr", 0);
    av_opt_set_double (swr, "precision", 20.0, 0);
    av_opt_set_double (swr, "cutoff", 0.913, 0);
    if (swr_init (swr) < 0)
    {
        swr_free (&swr);
        throw Error ("resampler: swr_init failed (is libswresample built with soxr?)");
    }
    return swr;
}

/** Runs swr_convert on count samples (nullptr = flush) and appends the output. */
void convert (SwrContext* swr, const float* in, int count, std::vector<float>& out)
{
    const int room = swr_get_out_samples (swr, count) + 16;
    const std::size_t start = out.size();
    out.resize (start + std::size_t (room));
    auto* dst = reinterpret_cast<uint8_t*> (out.data() + start);
    const auto* src = reinterpret_cast<const uint8_t*> (in);
    const int got = swr_convert (swr, &dst, room, in ? &src : nullptr, in ? count : 0);
    if (got < 0)
        throw Error ("resampler: swr_convert failed");
    out.resize (start + std::size_t (got));
}

std::size_t expectedLength (std::size_t fed, int fromRate, int toRate)
{
    return std::size_t (std::ceil (double (fed) * toRate / fromRate));
}
} // namespace

struct StreamingResampler::Impl
{
    SwrContext* swr = nullptr;
    std::size_t fed = 0;
    std::size_t produced = 0;

    ~Impl() { swr_free (&swr); }
};

StreamingResampler::StreamingResampler (int from, int to)
    : impl (std::make_unique<Impl>()), fromRate (from), toRate (to)
{
    checkRates (from, to);
    if (from != to)
        impl->swr = makeContext (from, to);
}

StreamingResampler::~StreamingResampler() = default;
StreamingResampler::StreamingResampler (StreamingResampler&&) noexcept = default;
StreamingResampler& StreamingResampler::operator= (StreamingResampler&&) noexcept = default;

void StreamingResampler::push (const float* samples, std::size_t count, std::vector<float>& out)
{
    const std::size_t before = out.size();
    impl->fed += count;
    if (impl->swr == nullptr)
        out.insert (out.end(), samples, samples + count);
    for (std::size_t done = 0; impl->swr != nullptr && done < count;)
    {
        const int n = int (std::min<std::size_t> (count - done, 1 << 16));
        convert (impl->swr, samples + done, n, out);
        done += std::size_t (n);
    }
    impl->produced += out.size() - before;
}

void StreamingResampler::finish (std::vector<float>& out)
{
    const std::size_t target = expectedLength (impl->fed, fromRate, toRate);
    if (impl->swr != nullptr)
    {
        std::vector<float> tail;
        convert (impl->swr, nullptr, 0, tail);
        const std::size_t keep = std::min (tail.size(), target > impl->produced ? target - impl->produced : 0);
        out.insert (out.end(), tail.begin(), tail.begin() + long (keep));
        impl->produced += keep;
    }
    if (impl->produced < target)
        out.insert (out.end(), target - impl->produced, 0.0f);
    impl->produced = std::max (impl->produced, target);
}

void StreamingResampler::reset()
{
    *this = StreamingResampler (fromRate, toRate);
}

std::vector<float> resample (const std::vector<float>& mono, int fromRate, int toRate)
{
    checkRates (fromRate, toRate);
    if (fromRate == toRate)
        return mono;
    StreamingResampler resampler (fromRate, toRate);
    std::vector<float> out;
    out.reserve (expectedLength (mono.size(), fromRate, toRate) + 64);
    resampler.push (mono.data(), mono.size(), out);
    resampler.finish (out);
    out.resize (expectedLength (mono.size(), fromRate, toRate));
    return out;
}

} // namespace ictus
