#include "audio/AudioDecoder.h"

#include "core/Error.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <type_traits>

extern "C"
{
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
}

namespace ictus
{

namespace
{
std::string avError (int code)
{
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror (code, text, sizeof (text));
    return text;
}

struct FormatCloser { void operator() (AVFormatContext* f) const { avformat_close_input (&f); } };
struct CodecCloser { void operator() (AVCodecContext* c) const { avcodec_free_context (&c); } };
struct PacketFree { void operator() (AVPacket* p) const { av_packet_free (&p); } };
struct FrameFree { void operator() (AVFrame* f) const { av_frame_free (&f); } };

/** One integer or float sample as float (integers scaled like FFmpeg and libsndfile: / 2^(bits - 1)). */
template <typename T>
float toFloat (T v)
{
    if constexpr (std::is_same_v<T, uint8_t>)
        return (float (v) - 128.0f) / 128.0f;
    else if constexpr (std::is_same_v<T, int16_t>)
        return float (v) / 32768.0f;
    else if constexpr (std::is_same_v<T, int32_t>)
        return float (double (v) / 2147483648.0);
    else if constexpr (std::is_same_v<T, int64_t>)
        return float (double (v) / 9223372036854775808.0);
    else
        return float (v);
}

/** Appends a decoded frame's samples, interleaved, to out (planar layouts are interleaved on the way). */
template <typename T>
void appendFrame (const AVFrame& frame, int channels, bool planar, float* out)
{
    const auto n = std::size_t (frame.nb_samples), c = std::size_t (channels);
    if (! planar)
    {
        const auto* src = reinterpret_cast<const T*> (frame.extended_data[0]);
        for (std::size_t i = 0; i < n * c; ++i)
            out[i] = toFloat (src[i]);
        return;
    }
    for (std::size_t ch = 0; ch < c; ++ch)
    {
        const auto* src = reinterpret_cast<const T*> (frame.extended_data[ch]);
        for (std::size_t i = 0; i < n; ++i)
            out[i * c + ch] = toFloat (src[i]);
    }
}

void convertFrame (const AVFrame& frame, int channels, float* out)
{
    const auto format = AVSampleFormat (frame.format);
    const bool planar = av_sample_fmt_is_planar (format) != 0;
    switch (av_get_packed_sample_fmt (format))
    {
        case AV_SAMPLE_FMT_U8:  appendFrame<uint8_t> (frame, channels, planar, out); break;
        case AV_SAMPLE_FMT_S16: appendFrame<int16_t> (frame, channels, planar, out); break;
        case AV_SAMPLE_FMT_S32: appendFrame<int32_t> (frame, channels, planar, out); break;
        case AV_SAMPLE_FMT_S64: appendFrame<int64_t> (frame, channels, planar, out); break;
        case AV_SAMPLE_FMT_FLT: appendFrame<float> (frame, channels, planar, out); break;
        case AV_SAMPLE_FMT_DBL: appendFrame<double> (frame, channels, planar, out); break;
        default: throw Error ("decoder: unsupported sample format " + std::to_string (frame.format));
    }
}

/** The mean of c interleaved channel values (librosa.to_mono: np.mean over the channels). */
float channelMean (const float* values, std::size_t c)
{
    float sum = 0.0f;
    for (std::size_t k = 0; k < c; ++k)
        sum += values[k];
    return c == 1 ? sum : sum / float (c);
}

class Decoder
{
public:
    /** Opens the file; mixDown = keep only the channel mean (halves the memory for stereo). */
    Decoder (const std::string& p, bool mixDown) : path (p), mono (mixDown) { open(); }

    AudioBuffer run()
    {
        std::unique_ptr<AVPacket, PacketFree> packet (av_packet_alloc());
        std::unique_ptr<AVFrame, FrameFree> frame (av_frame_alloc());
        while (av_read_frame (format.get(), packet.get()) >= 0)
        {
            if (packet->stream_index == stream)
                send (packet.get(), frame.get());
            av_packet_unref (packet.get());
        }
        send (nullptr, frame.get());
        if (audio.samples.empty())
            throw Error (path, "contains no audio samples (zero-length audio)");
        return std::move (audio);
    }

private:
    void open()
    {
        std::error_code ec;
        if (! std::filesystem::exists (path, ec))
            throw Error (path, "audio file not found");
        if (! std::filesystem::is_regular_file (path, ec))
            throw Error (path, "not a regular file");
        AVFormatContext* raw = nullptr;
        if (const int rc = avformat_open_input (&raw, path.c_str(), nullptr, nullptr); rc < 0)
            throw Error (path, "not a readable audio file (FFmpeg: " + avError (rc) + ")");
        format.reset (raw);
        if (const int rc = avformat_find_stream_info (raw, nullptr); rc < 0)
            throw Error (path, "cannot read stream information (FFmpeg: " + avError (rc) + ")");
        openCodec();
    }

    void openCodec()
    {
        const AVCodec* codec = nullptr;
        stream = av_find_best_stream (format.get(), AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
        if (stream < 0 || codec == nullptr)
            throw Error (path, stream == AVERROR_DECODER_NOT_FOUND ? "no decoder for its audio stream" : "no audio stream");
        codecContext.reset (avcodec_alloc_context3 (codec));
        avcodec_parameters_to_context (codecContext.get(), format->streams[stream]->codecpar);
        if (const int rc = avcodec_open2 (codecContext.get(), codec, nullptr); rc < 0)
            throw Error (path, "cannot open the audio decoder (FFmpeg: " + avError (rc) + ")");
        reserveForDuration();
    }

    /** Reserves the expected output size (from the container's duration, capped at 2 hours) to avoid regrowth. */
    void reserveForDuration()
    {
        const AVCodecParameters* p = format->streams[stream]->codecpar;
        const double seconds = format->duration > 0 ? double (format->duration) / AV_TIME_BASE : 0.0;
        if (seconds > 0.0 && seconds < 7200.0 && p->sample_rate > 0)
            audio.samples.reserve (std::size_t ((seconds + 1.0) * p->sample_rate * (mono ? 1 : std::max (1, p->ch_layout.nb_channels))));
    }

    void send (const AVPacket* packet, AVFrame* frame)
    {
        const int rc = avcodec_send_packet (codecContext.get(), packet);
        if (rc < 0 && rc != AVERROR_EOF)
            return; // a corrupt packet is skipped, as ffmpeg does
        while (avcodec_receive_frame (codecContext.get(), frame) >= 0)
        {
            append (*frame);
            av_frame_unref (frame);
        }
    }

    void append (const AVFrame& frame)
    {
        const int channels = frame.ch_layout.nb_channels;
        if (audio.channels == 0)
        {
            audio.channels = channels;
            audio.sampleRate = frame.sample_rate;
        }
        if (channels != audio.channels || frame.sample_rate != audio.sampleRate)
            throw Error (path, "the audio stream changes its channel count or rate mid-stream");
        const auto n = std::size_t (frame.nb_samples), c = std::size_t (channels);
        if (! mono || c == 1)
        {
            const std::size_t at = audio.samples.size();
            audio.samples.resize (at + n * c);
            convertFrame (frame, channels, audio.samples.data() + at);
            return;
        }
        scratch.resize (n * c);
        convertFrame (frame, channels, scratch.data());
        for (std::size_t i = 0; i < n; ++i)
            audio.samples.push_back (channelMean (scratch.data() + i * c, c));
    }

    std::string path;
    std::unique_ptr<AVFormatContext, FormatCloser> format;
    std::unique_ptr<AVCodecContext, CodecCloser> codecContext;
    int stream = -1;
    bool mono = false;
    AudioBuffer audio; ///< interleaved, or the channel mean when mono (channels still says the source's count)
    std::vector<float> scratch;
};
} // namespace

AudioBuffer decodeAudio (const std::string& path)
{
    return Decoder (path, false).run();
}

MonoAudio mixToMono (const AudioBuffer& audio)
{
    MonoAudio mono;
    mono.sampleRate = audio.sampleRate;
    mono.sourceChannels = audio.channels;
    const std::size_t frames = audio.frames();
    const auto channels = std::size_t (audio.channels);
    mono.samples.resize (frames);
    for (std::size_t i = 0; i < frames; ++i)
        mono.samples[i] = channelMean (audio.samples.data() + i * channels, channels);
    return mono;
}

MonoAudio decodeMono (const std::string& path)
{
    AudioBuffer mixed = Decoder (path, true).run();
    MonoAudio mono;
    mono.samples = std::move (mixed.samples);
    mono.sampleRate = mixed.sampleRate;
    mono.sourceChannels = mixed.channels;
    return mono;
}

} // namespace ictus
