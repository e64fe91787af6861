// The streaming mel against the whole-file mel: exact at the STFT rate for the same reference, and the measured
// departures of the 90 Hz output (nominal time grid, running-max or fixed reference) on synthetic music.

#include "AudioTestUtil.h"

#include "audio/MelKernel.h"
#include "audio/MelSpectrogram.h"
#include "audio/Resampler.h"
#include "audio/StreamingMel.h"
#include "ictus/Error.h"

#include <random>

using namespace ictus;

namespace
{
/** Feeds the signal in random chunks of 1..maxChunk samples and finishes. */
MelFrames stream (const std::vector<float>& y, const StreamingMelOptions& options, std::size_t maxChunk = 4096,
                  unsigned seed = 3)
{
    StreamingMel mel (options);
    MelFrames out;
    std::mt19937 rng (seed);
    for (std::size_t at = 0; at < y.size();)
    {
        const std::size_t n = std::min<std::size_t> (y.size() - at, 1 + rng() % maxChunk);
        mel.push (y.data() + at, n, out);
        at += n;
    }
    mel.finish (out);
    return out;
}

/** The whole-file mel normalized with ref and resized on the streaming path's nominal time grid. */
MelFrames wholeOnNominalGrid (const std::vector<float>& y22k, float ref)
{
    const MelPower power = melPower (y22k);
    const auto normalized = normalizeMel (power, ref);
    MelFrames out;
    out.frames = melFrameCount (y22k.size());
    for (int j = 0; j < out.frames; ++j)
    {
        const auto tap = detail::linearTap (j, melspec::nominalScale, power.frames);
        const float* a = normalized.data() + std::size_t (tap.index) * layout::melBins;
        const float* b = tap.frac > 0.0f ? a + layout::melBins : a;
        for (int m = 0; m < layout::melBins; ++m)
            out.values.push_back (a[m] * (1.0f - tap.frac) + b[m] * tap.frac);
    }
    return out;
}

StreamingMelOptions fixedAt (float ref, int rate = layout::sampleRate)
{
    StreamingMelOptions o;
    o.inputRate = rate;
    o.normalization = StreamingMelOptions::Normalization::Fixed;
    o.fixedPower = ref;
    return o;
}

std::size_t bins (int frames)
{
    return std::size_t (frames) * layout::melBins;
}
} // namespace

TEST (StreamingMel, EqualsWholeFileExactlyForTheSameReferenceAndGrid)
{
    const auto y = test::synthMusic (12.0, layout::sampleRate);
    const float ref = melPower (y).maxValue();
    const MelFrames streamed = stream (y, fixedAt (ref)), whole = wholeOnNominalGrid (y, ref);
    ASSERT_EQ (streamed.frames, whole.frames);
    EXPECT_EQ (test::maxAbsDiff (streamed.values, whole.values), 0.0);
}

TEST (StreamingMel, ChunkSizeDoesNotMatter)
{
    const auto y = test::synthMusic (4.0, layout::sampleRate);
    const MelFrames a = stream (y, {}, 64, 1), b = stream (y, {}, 20000, 2);
    ASSERT_EQ (a.frames, b.frames);
    EXPECT_EQ (a.values, b.values);
}

TEST (StreamingMel, FrameCountMatchesSection2AfterFinish)
{
    for (std::size_t n : { 245u, 22050u, 22050u * 3 + 123u })
        EXPECT_EQ (stream (test::sine (440.0, 0.3, n, 22050), {}).frames, melFrameCount (n)) << n;
}

TEST (StreamingMel, EmitsFramesBeforeTheStreamEnds)
{
    StreamingMel mel;
    MelFrames out;
    const auto y = test::sine (440.0, 0.3, 22050, 22050);
    mel.push (y.data(), y.size(), out);
    const double lagFrames = 90.0 - out.frames;
    std::printf ("after 1 s of audio: %d frames out, lag %.0f frames (%.1f ms); latencySamples %zu\n", out.frames,
                 lagFrames, lagFrames / 0.09, mel.latencySamples());
    EXPECT_GE (out.frames, 90 - 8); // half a window (46 ms) + one STFT frame of look-ahead
    EXPECT_EQ (out.frames, mel.framesEmitted());
}

TEST (StreamingMel, NominalGridDepartsLittleFromTheWholeFileResize)
{
    const auto y = test::synthMusic (30.0, layout::sampleRate);
    const float ref = melPower (y).maxValue();
    const MelFrames streamed = stream (y, fixedAt (ref)), whole = melSpectrogram (y);
    ASSERT_EQ (streamed.frames, whole.frames);
    const double mean = test::meanAbsDiff (streamed.values, whole.values);
    const double firstTenSeconds = test::maxAbsDiff (streamed.values, whole.values, 0, bins (900));
    std::printf ("time grid 245/256 vs whole-file: mean |diff| %.4f, max over the first 10 s %.4f, max overall %.4f\n",
                 mean, firstTenSeconds, test::maxAbsDiff (streamed.values, whole.values));
    EXPECT_LT (mean, 0.01);
}

TEST (StreamingMel, RunningMaxEqualsWholeFileAfterTheLoudestFrame)
{
    const auto y = test::synthMusic (20.0, layout::sampleRate);
    const MelPower power = melPower (y);
    const float ref = power.maxValue();
    int loudest = 0;
    for (int t = 0; t < power.frames; ++t)
        for (int m = 0; m < layout::melBins; ++m)
            if (power.values[bins (t) + std::size_t (m)] == ref)
                loudest = t;
    const MelFrames streamed = stream (y, {}), whole = wholeOnNominalGrid (y, ref);
    const std::size_t after = bins (int (std::ceil ((loudest + 2) / melspec::nominalScale)));
    EXPECT_EQ (test::maxAbsDiff (streamed.values, whole.values, after), 0.0);
    const double before = test::meanAbsDiff (streamed.values, whole.values, 0, after);
    std::printf ("running max: loudest STFT frame %d (%.2f s); mean |diff| before it %.4f, max %.4f; after it 0\n",
                 loudest, loudest * 256.0 / 22050, before, test::maxAbsDiff (streamed.values, whole.values, 0, after));
    for (std::size_t i = 0; i < after; ++i)
        ASSERT_GE (streamed.values[i], whole.values[i] - 1e-6f) << "a lower reference can only brighten";
}

TEST (StreamingMel, DepartureFiguresOnSyntheticMusic)
{
    // Figures for the report: the §2 whole-file mel against the streaming mel in each normalization mode, at 44.1 kHz.
    const auto y44 = test::synthMusic (30.0, 44100);
    const auto y22 = resample (y44, 44100);
    const MelFrames whole = melSpectrogram (y22);
    const float ref = melPower (y22).maxValue();
    StreamingMelOptions running;
    running.inputRate = 44100;
    const MelFrames a = stream (y44, running), b = stream (y44, fixedAt (ref, 44100)),
                    c = stream (y44, fixedAt (100.0f, 44100));
    std::printf ("whole-file ref (max mel power) %.4g\n", ref);
    for (auto [name, m] :
         { std::pair { "running max", &a }, std::pair { "fixed = true max", &b }, std::pair { "fixed = 100", &c } })
    {
        ASSERT_EQ (m->frames, whole.frames);
        std::printf ("%-17s mean |diff| %.4f, max %.4f, mean over the last 10 s %.4f\n", name,
                     test::meanAbsDiff (m->values, whole.values), test::maxAbsDiff (m->values, whole.values),
                     test::meanAbsDiff (m->values, whole.values, bins (whole.frames - 900)));
    }
    EXPECT_LT (test::meanAbsDiff (b.values, whole.values), 0.01);
}

TEST (StreamingMel, ResetForgetsTheRunningMax)
{
    StreamingMel mel;
    MelFrames out;
    const auto loud = test::sine (440.0, 0.9, 22050, 22050);
    mel.push (loud.data(), loud.size(), out);
    EXPECT_GT (mel.currentReference(), 1000.0f);
    mel.reset();
    EXPECT_EQ (mel.currentReference(), StreamingMelOptions().floorPower);
    EXPECT_EQ (mel.samplesFed(), 0u);
}

TEST (StreamingMel, RejectsBadOptions)
{
    StreamingMelOptions o;
    o.inputRate = 0;
    EXPECT_THROW (StreamingMel { o }, Error);
    o.inputRate = 44100;
    o.floorPower = -1.0f;
    EXPECT_THROW (StreamingMel { o }, Error);
}

TEST (StreamingMel, FinishTwiceAddsNothingAndPushAfterFinishThrows)
{
    StreamingMel mel;
    MelFrames out;
    const auto y = test::sine (440.0, 0.3, 22050, 22050);
    mel.push (y.data(), y.size(), out);
    mel.finish (out);
    ASSERT_EQ (out.frames, 90);
    mel.finish (out);
    EXPECT_EQ (out.frames, 90);
    EXPECT_THROW (mel.push (y.data(), y.size(), out), Error);
}
