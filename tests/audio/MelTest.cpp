// The mel spectrogram against golden fixtures written by scripts/fixtures/mel_fixtures.py (numpy, from the
// formulas of spec section 2), plus behaviour checks.

#include "AudioTestUtil.h"

#include "audio/MelSpectrogram.h"
#include "audio/Resampler.h"
#include "ictus/Error.h"
#include "core/Npy.h"

#include <algorithm>

using namespace ictus;

namespace
{
std::vector<float> fixture (const std::string& name)
{
    return readNpy (test::repoPath ("tests/audio/fixtures/" + name + ".npy")).toFloats();
}

/** The largest |a - b| / max|b| over bins whose expected value is above floorRel * max|b|. */
double maxRelativeError (const std::vector<float>& a, const std::vector<float>& b, double floorRel)
{
    const double peak = *std::max_element (b.begin(), b.end());
    double worst = 0.0;
    for (std::size_t i = 0; i < std::min (a.size(), b.size()); ++i)
        if (b[i] > floorRel * peak)
            worst = std::max (worst, std::abs (double (a[i]) - b[i]) / b[i]);
    return worst;
}

class MelFixture : public ::testing::TestWithParam<std::string>
{
};
} // namespace

TEST (Mel, FilterbankMatchesSlaneyFormula)
{
    const auto expected = fixture ("mel_filterbank");
    const auto& actual = slaneyMelFilterbank();
    ASSERT_EQ (actual.size(), expected.size());
    const double diff = test::maxAbsDiff (actual, expected);
    const double peak = *std::max_element (expected.begin(), expected.end());
    std::printf ("filterbank: max |diff| %.3g (peak weight %.4g)\n", diff, peak);
    EXPECT_LT (diff, 1e-6 * peak); // both round float64 formulas to float32: at most a few ulps apart
}

TEST_P (MelFixture, PowerMatchesNumpyWithin1e4Relative)
{
    const auto input = fixture ("mel_input_" + GetParam());
    const auto expected = fixture ("mel_power_" + GetParam());
    const MelPower power = melPower (input);
    ASSERT_EQ (power.values.size(), expected.size());
    // float32 FFT vs float64: bins within 60 dB of the peak agree to 1e-4 relative (measured worst: see output)
    const double rel = maxRelativeError (power.values, expected, 1e-6);
    std::printf ("%s: mel power max relative error %.3g (bins within 60 dB of the peak)\n", GetParam().c_str(), rel);
    EXPECT_LT (rel, 1e-4);
}

TEST_P (MelFixture, OutputMatchesNumpyWithin1e5)
{
    const auto input = fixture ("mel_input_" + GetParam());
    const auto expected = fixture ("mel_expected_" + GetParam());
    const MelFrames mel = melSpectrogram (input);
    ASSERT_EQ (std::size_t (mel.frames) * layout::melBins, expected.size());
    EXPECT_EQ (mel.frames, melFrameCount (input.size()));
    const double worst = test::maxAbsDiff (mel.values, expected), mean = test::meanAbsDiff (mel.values, expected);
    std::printf ("%s: %d frames, normalized mel max |diff| %.3g, mean %.3g\n", GetParam().c_str(), mel.frames, worst,
                 mean);
    EXPECT_LT (worst, 1e-5); // values in [0, 1]; 1e-5 = 0.0008 dB
}

INSTANTIATE_TEST_SUITE_P (Signals, MelFixture, ::testing::Values ("sine", "chirp", "clicks", "noise"));

TEST (Mel, FrameCountsFollowSection2)
{
    EXPECT_EQ (stftFrameCount (0), 1);
    EXPECT_EQ (stftFrameCount (255), 1);
    EXPECT_EQ (stftFrameCount (256), 2);
    EXPECT_EQ (melFrameCount (22050), 90);
    EXPECT_EQ (melFrameCount (22050 * 60), 5400);
    EXPECT_EQ (melFrameCount (244), 0);
    EXPECT_EQ (melFrameCount (245), 1);
}

TEST (Mel, SineLightsItsOwnBandAfterTheFlip)
{
    const MelFrames mel = melSpectrogram (test::sine (1000.0, 0.5, 22050 * 2, layout::sampleRate));
    // 1000 Hz is mel 15 on the Slaney scale; the 130 band edges are mel(11025) / 129 apart, with
    // mel(11025) = 15 + ln(11.025) / (ln(6.4) / 27) = 49.911; band m peaks at edge m + 1
    const int ascending = int (std::lround (15.0 / (49.911 / 129.0))) - 1;
    int brightest = 0;
    for (int b = 0; b < layout::melBins; ++b)
        if (mel.at (90, b) > mel.at (90, brightest))
            brightest = b;
    EXPECT_NEAR (brightest, layout::melBins - 1 - ascending, 1);
    EXPECT_FLOAT_EQ (mel.at (90, brightest), 1.0f);
}

TEST (Mel, ClickTrackIsBrightestAtTheClicks)
{
    const auto input = fixture ("mel_input_clicks");
    const MelFrames mel = melSpectrogram (input);
    auto loudness = [&mel] (int f)
    {
        double s = 0.0;
        for (int b = 0; b < layout::melBins; ++b)
            s += mel.at (f, b);
        return s;
    };
    for (double onset = 0.25; onset < 3.7; onset += 0.5)
    {
        const int atClick = int (onset * 90.0), between = int ((onset + 0.25) * 90.0);
        EXPECT_GT (loudness (atClick + 1), loudness (between) + 10.0) << "click at " << onset << " s";
    }
}

TEST (Mel, SilenceNormalizesToOneAsLibrosaDoes)
{
    const MelFrames mel = melSpectrogram (std::vector<float> (22050, 0.0f));
    ASSERT_EQ (mel.frames, 90);
    EXPECT_TRUE (std::all_of (mel.values.begin(), mel.values.end(), [] (float v) { return v == 1.0f; }));
}

TEST (Mel, ValuesLieInUnitIntervalWithFloorAtZero)
{
    const MelFrames mel = melSpectrogram (fixture ("mel_input_sine"));
    const auto [lo, hi] = std::minmax_element (mel.values.begin(), mel.values.end());
    EXPECT_GE (*lo, 0.0f);
    EXPECT_FLOAT_EQ (*hi, 1.0f);
    EXPECT_FLOAT_EQ (*lo, 0.0f); // a pure tone leaves the far bands more than 80 dB down
}

TEST (Mel, AudioShorterThanOneFrameIsAnError)
{
    EXPECT_THROW (melSpectrogram (std::vector<float> (100, 0.1f)), Error);
}

TEST (Mel, FromFileEqualsInMemoryForAFloatWavAt22050)
{
    const auto input = fixture ("mel_input_noise");
    const std::string path = test::tempDir ("mel-from-file") + "/noise.wav";
    test::writeWav (path, input, layout::sampleRate, 1, true);
    const MelFrames fromFile = melFromFile (path), inMemory = melSpectrogram (input);
    ASSERT_EQ (fromFile.frames, inMemory.frames);
    EXPECT_EQ (test::maxAbsDiff (fromFile.values, inMemory.values), 0.0);
}

TEST (Mel, FromFileCapsAtMaxSeconds)
{
    const std::string path = test::tempDir ("mel-cap") + "/tone.wav";
    test::writeWav (path, test::sine (440.0, 0.3, 22050 * 3, 22050), 22050, 1);
    EXPECT_EQ (melFromFile (path, 2.0).frames, 180);
    EXPECT_EQ (melFromFile (path).frames, 270);
}

TEST (Mel, FromFileReportsAMissingFile)
{
    try
    {
        melFromFile ("/nonexistent/music.mp3");
        FAIL() << "no error";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("/nonexistent/music.mp3"), std::string::npos) << e.what();
    }
}

TEST (Mel, FromFileAt44100EqualsResampledInMemory)
{
    const auto y = test::synthMusic (3.0, 44100);
    const std::string path = test::tempDir ("mel-44k") + "/music.wav";
    test::writeWav (path, y, 44100, 1, true);
    const MelFrames fromFile = melFromFile (path), inMemory = melFromSamples (y, 44100);
    ASSERT_EQ (fromFile.frames, 270);
    // The file is resampled block by block, the buffer in one go: the same filter, last-bit rounding apart.
    const double diff = test::maxAbsDiff (fromFile.values, inMemory.values);
    std::printf ("mel of a 44.1 kHz file (streamed) vs in memory: max |diff| %.3g\n", diff);
    EXPECT_LT (diff, 1e-5);
}

TEST (Mel, ExcerptOfAFileIsTheCutAudioResampled)
{
    const auto y = test::synthMusic (4.0, 44100);
    const std::string path = test::tempDir ("mel-excerpt") + "/music.wav";
    test::writeWav (path, y, 44100, 1, true);
    const auto excerpt = loadExcerptForMel (path, 1.0, 1.5);
    const std::vector<float> cut (y.begin() + 44100, y.begin() + 44100 + 66150);
    const auto expected = resample (cut, 44100);
    ASSERT_EQ (excerpt.size(), expected.size());
    EXPECT_LT (test::maxAbsDiff (excerpt, expected), 1e-6);
    EXPECT_EQ (loadExcerptForMel (path, 3.0, 0.0).size(),
               resample (std::vector<float> (y.begin() + 3 * 44100, y.end()), 44100).size());
    EXPECT_TRUE (loadExcerptForMel (path, 5.0, 1.0).empty()) << "a start past the end leaves nothing";
}
