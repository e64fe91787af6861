// Decoding every common format (made at test time with the ffmpeg CLI from a generated WAV) and every bad input.

#include "AudioTestUtil.h"

#include "audio/AudioDecoder.h"
#include "ictus/Error.h"

#include <fstream>

using namespace ictus;

namespace
{
constexpr int rate = 44100;
constexpr std::size_t frames = 2 * rate;

/** A 2-s stereo WAV: left 440 Hz at 0.5, right 440 Hz at 0.3 in phase, so the channel mean is 440 Hz at 0.4. */
std::string stereoWav()
{
    static const std::string path = []
    {
        const auto left = test::sine (440.0, 0.5, frames, rate), right = test::sine (440.0, 0.3, frames, rate);
        std::vector<float> interleaved;
        for (std::size_t i = 0; i < frames; ++i)
            interleaved.insert (interleaved.end(), { left[i], right[i] });
        const std::string p = test::tempDir ("decoder-source") + "/stereo.wav";
        test::writeWav (p, interleaved, rate, 2);
        return p;
    }();
    return path;
}

/** The message of the ictus::Error that decodeMono throws for path (fails the test when none is thrown). */
std::string decodeError (const std::string& path)
{
    try
    {
        decodeMono (path);
    }
    catch (const Error& e)
    {
        return e.what();
    }
    ADD_FAILURE() << "no ictus::Error for " << path;
    return {};
}

struct Format
{
    const char* extension;
    const char* options;
    std::size_t lengthSlack; ///< samples the codec may add or drop at the ends
    double amplitudeTolerance;
};

class DecodeFormat : public ::testing::TestWithParam<Format>
{
};
} // namespace

TEST_P (DecodeFormat, GivesTheChannelMeanAtTheFileRate)
{
    const Format format = GetParam();
    const std::string path =
        test::tempDir (std::string ("decoder-") + format.extension) + "/stereo." + format.extension;
    ASSERT_TRUE (std::string (format.extension) == "wav" || test::ffmpegConvert (stereoWav(), path, format.options));
    const MonoAudio mono = decodeMono (std::string (format.extension) == "wav" ? stereoWav() : path);
    EXPECT_EQ (mono.sampleRate, rate);
    EXPECT_EQ (mono.sourceChannels, 2);
    EXPECT_NEAR (double (mono.samples.size()), double (frames), double (format.lengthSlack));
    const std::size_t from = rate / 4, to = from + rate; // one second, whole periods of 440 Hz
    const double amplitude = test::toneAmplitude (mono.samples, 440.0, rate, from, to);
    const double elsewhere = test::toneAmplitude (mono.samples, 660.0, rate, from, to);
    std::printf ("%s: %zu samples, 440 Hz amplitude %.5f (expected 0.4), 660 Hz %.2g\n", format.extension,
                 mono.samples.size(), amplitude, elsewhere);
    EXPECT_NEAR (amplitude, 0.4, format.amplitudeTolerance);
    EXPECT_LT (elsewhere, 0.01);
}

INSTANTIATE_TEST_SUITE_P (Formats, DecodeFormat,
                          ::testing::Values (Format { "wav", "", 0, 1e-4 }, Format { "flac", "-c:a flac", 0, 1e-4 },
                                             Format { "mp3", "-c:a libmp3lame -b:a 192k", 1200, 0.02 },
                                             Format { "ogg", "-c:a libvorbis -q:a 5", 1200, 0.01 },
                                             Format { "m4a", "-c:a aac -b:a 192k", 2100, 0.01 }),
                          [] (const auto& info) { return std::string (info.param.extension); });

TEST (Decoder, LosslessFormatsDecodeBitIdenticalToTheWav)
{
    const std::string flac = test::tempDir ("decoder-lossless") + "/same.flac";
    ASSERT_TRUE (test::ffmpegConvert (stereoWav(), flac, "-c:a flac"));
    EXPECT_EQ (decodeAudio (flac).samples, decodeAudio (stereoWav()).samples);
}

TEST (Decoder, InterleavedVariantKeepsEachChannel)
{
    const AudioBuffer audio = decodeAudio (stereoWav());
    ASSERT_EQ (audio.channels, 2);
    ASSERT_EQ (audio.frames(), frames);
    std::vector<float> left, right;
    for (std::size_t i = 0; i < audio.frames(); ++i)
    {
        left.push_back (audio.samples[2 * i]);
        right.push_back (audio.samples[2 * i + 1]);
    }
    EXPECT_NEAR (test::toneAmplitude (left, 440.0, rate, 0, rate), 0.5, 1e-4);
    EXPECT_NEAR (test::toneAmplitude (right, 440.0, rate, 0, rate), 0.3, 1e-4);
    EXPECT_NEAR (audio.seconds(), 2.0, 1e-9);
}

TEST (Decoder, SixteenBitSamplesScaleByTwoToThe15)
{
    const std::string path = test::tempDir ("decoder-steps") + "/steps.wav";
    test::writeWav (path, { -1.0f, -0.5f, 0.0f, 0.25f }, 8000, 1);
    EXPECT_EQ (decodeMono (path).samples, (std::vector<float> { -1.0f, -0.5f, 0.0f, 0.25f }));
}

TEST (Decoder, ReaderBlocksConcatenateToTheWholeDecode)
{
    const auto whole = decodeAudio (stereoWav());
    AudioReader reader (stereoWav());
    EXPECT_EQ (reader.sampleRate(), rate);
    EXPECT_EQ (reader.channels(), 2);
    EXPECT_NEAR (reader.durationSeconds(), 2.0, 0.01);
    std::vector<float> all, block;
    std::size_t blocks = 0, largest = 0;
    while (reader.read (block))
    {
        all.insert (all.end(), block.begin(), block.end());
        largest = std::max (largest, block.size());
        ++blocks;
    }
    EXPECT_TRUE (block.empty());
    EXPECT_FALSE (reader.read (block)) << "the end stays the end";
    EXPECT_EQ (all, whole.samples);
    EXPECT_EQ (reader.framesRead(), frames);
    EXPECT_GT (blocks, 10u) << "read in pieces, not whole";
    EXPECT_LE (largest, std::size_t (2 * 16384));
}

TEST (Decoder, ReaderSkipContinuesExactlyAfterTheSkippedFrames)
{
    const auto whole = decodeAudio (stereoWav());
    AudioReader reader (stereoWav());
    reader.skip (12345);
    EXPECT_EQ (reader.framesRead(), 12345u);
    std::vector<float> rest, block;
    while (reader.read (block))
        rest.insert (rest.end(), block.begin(), block.end());
    EXPECT_EQ (rest, std::vector<float> (whole.samples.begin() + 2 * 12345, whole.samples.end()));
    AudioReader past (stereoWav());
    past.skip (10 * frames);
    EXPECT_EQ (past.framesRead(), frames) << "a skip past the end stops at the end";
    EXPECT_FALSE (past.read (block));
}

TEST (Decoder, MissingFileNamesTheFile)
{
    const std::string message = decodeError ("/nonexistent/folder/song.wav");
    EXPECT_NE (message.find ("/nonexistent/folder/song.wav"), std::string::npos) << message;
    EXPECT_NE (message.find ("not found"), std::string::npos) << message;
}

TEST (Decoder, FolderIsNotAnAudioFile)
{
    const std::string dir = test::tempDir ("decoder-folder");
    EXPECT_NE (decodeError (dir).find ("not a regular file"), std::string::npos);
}

TEST (Decoder, GarbageFileIsUnreadable)
{
    const std::string path = test::tempDir ("decoder-garbage") + "/garbage.mp3";
    std::ofstream (path) << "this is not audio at all, just some words in a text file\n";
    const std::string message = decodeError (path);
    EXPECT_NE (message.find (path), std::string::npos) << message;
    EXPECT_TRUE (message.find ("not a readable audio file") != std::string::npos
                 || message.find ("no audio stream") != std::string::npos)
        << message;
}

TEST (Decoder, VideoOnlyFileHasNoAudioStream)
{
    const std::string path = test::tempDir ("decoder-picture") + "/picture.png";
    ASSERT_TRUE (
        test::run ("ffmpeg -nostdin -y -loglevel error -f lavfi -i color=c=red:s=16x16 -frames:v 1 '" + path + "'"));
    const std::string message = decodeError (path);
    EXPECT_NE (message.find (path), std::string::npos) << message;
    EXPECT_NE (message.find ("no audio stream"), std::string::npos) << message;
}

TEST (Decoder, ZeroLengthAudioIsAnError)
{
    const std::string path = test::tempDir ("decoder-empty") + "/empty.wav";
    test::writeWav (path, {}, 44100, 2);
    const std::string message = decodeError (path);
    EXPECT_NE (message.find (path), std::string::npos) << message;
    EXPECT_NE (message.find ("no audio samples"), std::string::npos) << message;
}

TEST (Decoder, TruncatedMp3IsAnErrorNotACrash)
{
    const std::string dir = test::tempDir ("decoder-truncated"), full = dir + "/full.mp3", cut = dir + "/cut.mp3";
    ASSERT_TRUE (test::ffmpegConvert (stereoWav(), full, "-c:a libmp3lame"));
    ASSERT_TRUE (test::run ("head -c 300 '" + full + "' > '" + cut + "'"));
    try
    {
        const MonoAudio mono = decodeMono (cut); // a few frames may survive: then it is valid (short) audio
        EXPECT_LT (mono.samples.size(), frames);
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find (cut), std::string::npos) << e.what();
    }
}

TEST (Decoder, EverySampleFormatScalesToTheSameSignal)
{
    // u8, s16, s24 (decoded as s32), s32, f32, f64, and planar float (vorbis) all give the 0.4-amplitude tone
    const std::string dir = test::tempDir ("decoder-formats");
    for (std::string codec : { "pcm_u8", "pcm_s16le", "pcm_s24le", "pcm_s32le", "pcm_f32le", "pcm_f64le" })
    {
        const std::string path = dir + "/" + codec + ".wav";
        ASSERT_TRUE (test::ffmpegConvert (stereoWav(), path, "-c:a " + codec));
        const MonoAudio mono = decodeMono (path);
        ASSERT_EQ (mono.samples.size(), frames) << codec;
        const double tolerance = codec == "pcm_u8" ? 5e-3 : 1e-4;
        EXPECT_NEAR (test::toneAmplitude (mono.samples, 440.0, rate, 0, rate), 0.4, tolerance) << codec;
    }
}

TEST (Decoder, SixChannelsMixToTheirMean)
{
    const std::string dir = test::tempDir ("decoder-51"), path = dir + "/six.wav";
    std::vector<float> interleaved;
    for (std::size_t i = 0; i < std::size_t (rate); ++i)
        for (int c = 0; c < 6; ++c)
            interleaved.push_back (0.1f * float (c)); // constant levels 0, 0.1 ... 0.5: mean 0.25
    test::writeWav (path, interleaved, rate, 6, true);
    const MonoAudio mono = decodeMono (path);
    EXPECT_EQ (mono.sourceChannels, 6);
    ASSERT_EQ (mono.samples.size(), std::size_t (rate));
    EXPECT_NEAR (mono.samples[1000], 0.25f, 1e-6f);
}
