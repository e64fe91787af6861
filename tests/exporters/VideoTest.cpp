#include "../audio/AudioTestUtil.h"
#include "ExporterTestSupport.h"
#include "TestMotion.h"
#include "VideoExporter.h"
#include "ictus/Error.h"

extern "C"
{
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <cmath>
#include <fstream>
#include <iterator>

using namespace ictus;

namespace
{
struct StreamInfo
{
    AVMediaType kind = AVMEDIA_TYPE_UNKNOWN;
    AVCodecID codec = AV_CODEC_ID_NONE;
    int width = 0, height = 0, format = -1, sampleRate = 0, channels = 0;
    double frameRate = 0;
    long long packets = 0;
    double start = 0, end = 0; ///< first pts and last pts + duration, seconds (presentation times)
};

/** Reads an MP4 back in-process: every stream's codec and the presentation span of its packets. */
std::vector<StreamInfo> probe (const std::string& path)
{
    AVFormatContext* format = nullptr;
    if (avformat_open_input (&format, path.c_str(), nullptr, nullptr) < 0)
        return {};
    avformat_find_stream_info (format, nullptr);
    std::vector<StreamInfo> streams (format->nb_streams);
    std::vector<bool> seen (format->nb_streams, false);
    for (unsigned i = 0; i < format->nb_streams; ++i)
    {
        const AVCodecParameters* p = format->streams[i]->codecpar;
        streams[i].kind = p->codec_type;
        streams[i].codec = p->codec_id;
        streams[i].width = p->width;
        streams[i].height = p->height;
        streams[i].format = p->format;
        streams[i].sampleRate = p->sample_rate;
        streams[i].channels = p->ch_layout.nb_channels;
        streams[i].frameRate = av_q2d (format->streams[i]->avg_frame_rate);
    }
    AVPacket* packet = av_packet_alloc();
    while (av_read_frame (format, packet) >= 0)
    {
        StreamInfo& s = streams[std::size_t (packet->stream_index)];
        const double tb = av_q2d (format->streams[packet->stream_index]->time_base);
        const double start = packet->pts * tb, end = (packet->pts + packet->duration) * tb;
        if (! (packet->flags & AV_PKT_FLAG_DISCARD))
        {
            s.start = seen[std::size_t (packet->stream_index)] ? std::min (s.start, start) : start;
            s.end = std::max (s.end, end);
            seen[std::size_t (packet->stream_index)] = true;
            ++s.packets;
        }
        av_packet_unref (packet);
    }
    av_packet_free (&packet);
    avformat_close_input (&format);
    return streams;
}

std::vector<float> stereoTone (double seconds, int rate, double clickAt)
{
    std::vector<float> samples (std::size_t (seconds * rate) * 2);
    for (std::size_t i = 0; i < samples.size() / 2; ++i)
    {
        const float v = 0.3f * float (std::sin (2 * M_PI * 440.0 * double (i) / rate));
        samples[2 * i] = v;
        samples[2 * i + 1] = -v;
    }
    return samples;
}

/** Decodes the MP4's audio stream and returns the time of the first sample louder than the threshold (-1: none). */
double firstLoudAudioSecond (const std::string& path, float threshold)
{
    AVFormatContext* format = nullptr;
    if (avformat_open_input (&format, path.c_str(), nullptr, nullptr) < 0)
        return -1;
    avformat_find_stream_info (format, nullptr);
    const int index = av_find_best_stream (format, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
    const AVCodec* codec = avcodec_find_decoder (format->streams[index]->codecpar->codec_id);
    AVCodecContext* decoder = avcodec_alloc_context3 (codec);
    avcodec_parameters_to_context (decoder, format->streams[index]->codecpar);
    avcodec_open2 (decoder, codec, nullptr);
    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    double found = -1;
    const double tb = av_q2d (format->streams[index]->time_base);
    while (found < 0 && av_read_frame (format, packet) >= 0)
    {
        if (packet->stream_index == index && avcodec_send_packet (decoder, packet) >= 0)
            while (found < 0 && avcodec_receive_frame (decoder, frame) >= 0)
            {
                const auto* left = reinterpret_cast<const float*> (frame->data[0]); // AAC decodes to planar float
                for (int i = 0; i < frame->nb_samples && found < 0; ++i)
                    if (std::fabs (left[i]) > threshold)
                        found = frame->pts * tb + double (i) / decoder->sample_rate;
            }
        av_packet_unref (packet);
    }
    av_frame_free (&frame);
    av_packet_free (&packet);
    avcodec_free_context (&decoder);
    avformat_close_input (&format);
    return found;
}

std::string readAll (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    return { std::istreambuf_iterator<char> (in), {} };
}

VideoOptions smallVideo()
{
    VideoOptions options;
    options.width = 320;
    options.height = 240;
    return options;
}
} // namespace

TEST (Video, Mp4HoldsH264AndAacAlignedAtZeroWithEqualDurations)
{
    const std::string path = test::tempDir ("video-av") + "/conductor.mp4";
    const Motion motion = test::conductingMotion (90);
    const std::vector<float> music = stereoTone (4.0, 44100, 1.0);
    VideoOptions options = smallVideo();
    options.beatTimes = { 0.5, 1.0, 1.5 };
    options.showElapsed = true;
    options.title = "test";
    exportVideo (path, motion, { music.data(), music.size() / 2, 2, 44100 }, options);
    const auto streams = probe (path);
    ASSERT_EQ (streams.size(), 2u);
    const StreamInfo& video = streams[0].kind == AVMEDIA_TYPE_VIDEO ? streams[0] : streams[1];
    const StreamInfo& audio = streams[0].kind == AVMEDIA_TYPE_VIDEO ? streams[1] : streams[0];
    EXPECT_EQ (video.kind, AVMEDIA_TYPE_VIDEO);
    EXPECT_EQ (audio.kind, AVMEDIA_TYPE_AUDIO);
    EXPECT_EQ (video.codec, AV_CODEC_ID_H264);
    EXPECT_EQ (audio.codec, AV_CODEC_ID_AAC);
    EXPECT_EQ (video.format, AV_PIX_FMT_YUV420P);
    EXPECT_EQ (video.width, 320);
    EXPECT_EQ (video.height, 240);
    EXPECT_NEAR (video.frameRate, 30.0, 1e-6);
    EXPECT_EQ (video.packets, 90);
    EXPECT_EQ (audio.sampleRate, 44100);
    EXPECT_EQ (audio.channels, 2);
    std::printf ("video [%.4f, %.4f] s, audio [%.4f, %.4f] s\n", video.start, video.end, audio.start, audio.end);
    EXPECT_NEAR (video.start, 0.0, 1e-6);
    EXPECT_NEAR (video.end, 3.0, 1e-6);
    EXPECT_NEAR (audio.start, 0.0, 1.0 / 44100) << "the encoder's priming samples are cut by the edit list";
    EXPECT_NEAR (audio.end, 3.0, 1024.0 / 44100) << "audio cut to the video's 3 s (to one AAC frame)";
    const std::string bytes = readAll (path);
    EXPECT_LT (bytes.find ("moov"), bytes.find ("mdat")) << "+faststart puts the index first";
}

TEST (Video, AClickInTheMusicIsHeardAtItsTimeInTheVideo)
{
    const std::string path = test::tempDir ("video-click") + "/conductor.mp4";
    std::vector<float> music (std::size_t (3 * 48000) * 2, 0.0f);
    for (int i = 0; i < 480; ++i) // a 10 ms burst at 1 kHz starting at exactly 1 s
        music[std::size_t (48000 + i) * 2] = music[std::size_t (48000 + i) * 2 + 1] =
            0.8f * float (std::sin (2 * M_PI * i / 48.0));
    exportVideo (path, test::conductingMotion (90), { music.data(), music.size() / 2, 2, 48000 }, smallVideo());
    const double heard = firstLoudAudioSecond (path, 0.3f);
    std::printf ("click at 1.000 s is heard at %.4f s\n", heard);
    EXPECT_NEAR (heard, 1.0, 0.005) << "audio aligned with t = 0 to 5 ms (AAC pre-echo stays under the threshold)";
}

TEST (Video, MusicReadFromAFileFromAStartTimeIsHeardAtItsTimeInTheExcerpt)
{
    const std::string dir = test::tempDir ("video-file-start");
    std::vector<float> music (std::size_t (4 * 44100) * 2, 0.0f);
    for (int i = 0; i < 441; ++i) // a 10 ms burst at 1 kHz at 2.5 s into the file
        music[std::size_t (110250 + i) * 2] = music[std::size_t (110250 + i) * 2 + 1] =
            0.8f * float (std::sin (2 * M_PI * i / 44.1));
    test::writeWav (dir + "/../music.wav", music, 44100, 2, true);
    exportVideoWithAudioFile (dir + "/excerpt.mp4", test::conductingMotion (45), dir + "/../music.wav", smallVideo(),
                              {}, 1.5);
    const double heard = firstLoudAudioSecond (dir + "/excerpt.mp4", 0.3f);
    std::printf ("click at 2.5 s in the file, 1.0 s into the excerpt: heard at %.4f s\n", heard);
    EXPECT_NEAR (heard, 1.0, 0.005);
    const auto streams = probe (dir + "/excerpt.mp4");
    ASSERT_EQ (streams.size(), 2u);
    EXPECT_NEAR (streams[1].end, 1.5, 1024.0 / 44100) << "the music cut to the video's 45 frames";
    EXPECT_THROW (exportVideoWithAudioFile (dir + "/late.mp4", test::conductingMotion (45), dir + "/../music.wav",
                                            smallVideo(), {}, 5.0),
                  Error);
    EXPECT_FALSE (test::exists (dir + "/late.mp4")) << "a start past the music's end writes nothing";
}

TEST (Video, ShortAudioIsPaddedToTheVideosDurationAndOddRatesAreResampled)
{
    const std::string path = test::tempDir ("video-pad") + "/conductor.mp4";
    std::vector<float> mono (std::size_t (1.0 * 37000), 0.1f);
    exportVideo (path, test::conductingMotion (60), { mono.data(), mono.size(), 1, 37000 }, smallVideo());
    const auto streams = probe (path);
    ASSERT_EQ (streams.size(), 2u);
    const StreamInfo& audio = streams[1];
    EXPECT_EQ (audio.sampleRate, 48000);
    EXPECT_EQ (audio.channels, 1);
    EXPECT_NEAR (audio.end, 2.0, 1024.0 / 48000);
    EXPECT_NEAR (streams[0].end, 2.0, 1e-6);
}

TEST (Video, WithoutAudioThereIsOnlyAVideoStream)
{
    const std::string path = test::tempDir ("video-silent") + "/conductor.mp4";
    VideoOptions options = smallVideo();
    options.smooth = true;
    options.width = 256;
    options.height = 256;
    exportVideo (path, test::conductingMotion (45), {}, options);
    const auto streams = probe (path);
    ASSERT_EQ (streams.size(), 1u);
    EXPECT_EQ (streams[0].packets, 45);
    EXPECT_EQ (streams[0].width, 256);
}

TEST (Video, BadInputThrowsAClearErrorAndLeavesNoFile)
{
    const std::string dir = test::tempDir ("video-bad");
    const Motion good = test::conductingMotion (10);
    Motion nan = good;
    nan.xy[100] = std::nanf ("");
    auto message = [] (const std::function<void()>& f)
    {
        try
        {
            f();
        }
        catch (const Error& e)
        {
            return std::string (e.what());
        }
        return std::string ("no error");
    };
    EXPECT_NE (message ([&] { exportVideo (dir + "/a.mp4", Motion {}); }).find ("no frames"), std::string::npos);
    EXPECT_NE (message ([&] { exportVideo (dir + "/a.mp4", nan); }).find ("non-finite"), std::string::npos);
    VideoOptions odd = smallVideo();
    odd.width = 321;
    EXPECT_NE (message ([&] { exportVideo (dir + "/a.mp4", good, {}, odd); }).find ("size"), std::string::npos);
    std::vector<float> sound (100, 0.0f);
    EXPECT_NE (message (
                   [&] {
                       exportVideo (dir + "/a.mp4", good, { sound.data(), 100, 1, 100 });
                   })
                   .find ("rate"),
               std::string::npos);
    EXPECT_NE (message ([&] { exportVideo ("/nonexistent-folder/a.mp4", good); }).find ("/nonexistent-folder/a.mp4"),
               std::string::npos);
    {
        std::ofstream notAudio (dir + "/../not-audio.wav");
        notAudio << "this is not audio";
    }
    EXPECT_NE (message ([&] { exportVideoWithAudioFile (dir + "/a.mp4", good, dir + "/../not-audio.wav"); })
                   .find ("not-audio.wav"),
               std::string::npos);
    std::atomic<bool> stop { true };
    ExportControl control;
    control.cancel = &stop;
    EXPECT_NE (message ([&] { exportVideo (dir + "/a.mp4", good, {}, smallVideo(), control); }).find ("cancelled"),
               std::string::npos);
    EXPECT_EQ (test::entriesIn (dir), 0);
}

TEST (Video, BeatFlashFadesLinearlyAfterEachBeat)
{
    const std::vector<double> beats { 1.0, 2.0 };
    EXPECT_DOUBLE_EQ (beatFlashAt (beats, 0.99, 0.1), 0.0);
    EXPECT_DOUBLE_EQ (beatFlashAt (beats, 1.0, 0.1), 1.0);
    EXPECT_NEAR (beatFlashAt (beats, 1.05, 0.1), 0.5, 1e-9);
    EXPECT_DOUBLE_EQ (beatFlashAt (beats, 1.2, 0.1), 0.0);
    EXPECT_DOUBLE_EQ (beatFlashAt (beats, 2.0, 0.1), 1.0);
}
