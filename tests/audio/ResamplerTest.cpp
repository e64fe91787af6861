// Resampling to 22050 Hz (libswresample + soxr): frequency, amplitude, alignment, length, streaming, bad rates.

#include "AudioTestUtil.h"

#include "audio/Resampler.h"
#include "ictus/Error.h"

#include <random>

using namespace ictus;

namespace
{
class ResampleRate : public ::testing::TestWithParam<int>
{
};
} // namespace

TEST_P (ResampleRate, SineKeepsFrequencyAmplitudeAndPhase)
{
    const int from = GetParam();
    const double hz = 1000.0, amplitude = 0.5;
    const auto input = test::sine (hz, amplitude, std::size_t (from), from); // one second
    const auto out = resample (input, from, layout::sampleRate);
    ASSERT_EQ (out.size(), std::size_t (std::ceil (double (from) * 22050 / from)));
    const auto ideal = test::sine (hz, amplitude, out.size(), layout::sampleRate);
    const std::size_t lo = 2205, hi = out.size() - 2205; // away from the edges (the filter sees zeros beyond them)
    const double measured = test::toneAmplitude (out, hz, layout::sampleRate, lo, lo + 22050 / 2);
    const double error = test::maxAbsDiff (out, ideal, lo, hi);
    std::printf ("%6d Hz -> 22050: amplitude %.6f (expected 0.5), max |y - ideal sine| %.3g\n", from, measured, error);
    EXPECT_NEAR (measured, amplitude, 1e-4);
    EXPECT_LT (error, 1e-4); // also proves no added delay: a 1-sample shift would give 0.14
}

INSTANTIATE_TEST_SUITE_P (Rates, ResampleRate, ::testing::Values (8000, 11025, 16000, 44100, 48000, 96000, 192000));

TEST (Resampler, LengthIsCeilOfTheRatio)
{
    EXPECT_EQ (resample (std::vector<float> (1000, 0.0f), 44100).size(), 500u);
    EXPECT_EQ (resample (std::vector<float> (1001, 0.0f), 44100).size(), 501u);
    EXPECT_EQ (resample (std::vector<float> (4800, 0.0f), 48000).size(), 2205u);
    EXPECT_EQ (resample (std::vector<float> (7, 0.0f), 8000).size(), 20u);
}

TEST (Resampler, SameRateIsTheIdentity)
{
    const auto y = test::sine (300.0, 0.2, 5000, 22050);
    EXPECT_EQ (resample (y, 22050), y);
}

TEST (Resampler, RemovesContentAboveTheNewNyquist)
{
    const auto out = resample (test::sine (15000.0, 0.5, 44100, 44100), 44100);
    const double level = test::rms (out, 2205, out.size() - 2205);
    std::printf ("15 kHz at 44.1 kHz -> 22050: residual rms %.3g (input rms 0.354)\n", level);
    EXPECT_LT (level, 1e-4);
}

TEST (Resampler, StreamingInChunksEqualsOneShot)
{
    const auto input = test::synthMusic (3.0, 44100);
    const auto whole = resample (input, 44100);
    StreamingResampler stream (44100);
    std::vector<float> out;
    std::mt19937 rng (7);
    for (std::size_t at = 0; at < input.size();)
    {
        const std::size_t n = std::min<std::size_t> (input.size() - at, 1 + rng() % 3000);
        stream.push (input.data() + at, n, out);
        at += n;
    }
    stream.finish (out);
    ASSERT_EQ (out.size(), whole.size());
    const double diff = test::maxAbsDiff (out, whole);
    std::printf ("streaming vs one-shot resample: max |diff| %.3g\n", diff);
    EXPECT_LT (diff, 1e-6);
}

TEST (Resampler, StreamingResetStartsOver)
{
    const auto input = test::sine (500.0, 0.5, 4410, 44100);
    StreamingResampler stream (44100);
    std::vector<float> first, second;
    stream.push (input.data(), input.size(), first);
    stream.finish (first);
    stream.reset();
    stream.push (input.data(), input.size(), second);
    stream.finish (second);
    EXPECT_EQ (first, second);
}

TEST (Resampler, RejectsImpossibleRates)
{
    EXPECT_THROW (resample ({ 0.0f }, 0), Error);
    EXPECT_THROW (resample ({ 0.0f }, -44100), Error);
    EXPECT_THROW (StreamingResampler (44100, 0), Error);
}

extern "C"
{
#include <soxr.h>
}

TEST (Resampler, MatchesLibsoxrHqOneShot)
{
    // librosa 0.10's soxr_hq is libsoxr with soxr_quality_spec(SOXR_HQ, 0); call libsoxr directly and compare.
    for (int from : { 8000, 44100, 48000, 192000 })
    {
        auto input = test::synthMusic (2.0, from);
        const auto tone = test::sine (3000.0, 0.5, input.size(), from);
        for (std::size_t i = 0; i < input.size(); ++i)
            input[i] += tone[i];
        const auto ours = resample (input, from);
        std::vector<float> theirs (ours.size() + 64);
        const soxr_io_spec_t io = soxr_io_spec (SOXR_FLOAT32_I, SOXR_FLOAT32_I);
        const soxr_quality_spec_t quality = soxr_quality_spec (SOXR_HQ, 0);
        std::size_t done = 0;
        ASSERT_EQ (soxr_oneshot (from, 22050, 1, input.data(), input.size(), nullptr, theirs.data(), theirs.size(),
                                 &done, &io, &quality, nullptr),
                   nullptr);
        theirs.resize (ours.size(), 0.0f); // librosa's fix_length to ceil(n * ratio)
        const double diff = test::maxAbsDiff (ours, theirs);
        std::size_t worstAt = 0;
        for (std::size_t i = 0; i < ours.size(); ++i)
            if (std::abs (ours[i] - theirs[i]) >= diff)
                worstAt = i;
        std::printf ("%6d Hz: swr(soxr) vs soxr_oneshot(HQ): %zu vs %zu samples, max |diff| %.3g at %zu, middle %.3g "
                     "(peak %.3g)\n",
                     from, ours.size(), done, diff, worstAt, test::maxAbsDiff (ours, theirs, 2205, ours.size() - 2205),
                     double (*std::max_element (input.begin(), input.end())));
        // measured: up to 1.4e-6 more than 0.1 s from the ends (float32 rounding); within the filter's ring-down at
        // the two ends up to 2.4e-4 (8 kHz) and 2.3e-5 (44.1-192 kHz): swr primes and flushes soxr differently
        EXPECT_LT (test::maxAbsDiff (ours, theirs, 2205, ours.size() - 2205), 1e-5);
        EXPECT_LT (diff, 1e-3);
    }
}
