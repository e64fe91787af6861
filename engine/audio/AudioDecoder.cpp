#include "audio/AudioDecoder.h"

#include "ictus/Error.h"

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

struct FormatCloser
{
    void operator() (AVFormatContext* f) const { avformat_close_input (&f); }
};
struct CodecCloser
{
    void operator() (AVCodecContext* c) const { avcodec_free_context (&c); }
};
struct PacketFree
{
    void operator() (AVPacket* p) const { av_packet_free (&p); }
};
struct FrameFree
{
    void operator() (AVFrame* f) const { av_frame_free (&f); }
};

/** One integer or float sample as float (integers scaled like FFmpeg and libsndfile: / 2^(bits - 1)). */
template<typename T>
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
template<typename T>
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
        case AV_SAMPLE_FMT_U8:
            appendFrame<uint8_t> (frame, channels, planar, out);
            break;
        case AV_SAMPLE_FMT_S16:
            appendFrame<int16_t> (frame, channels, planar, out);
            break;
        case AV_SAMPLE_FMT_S32:
            appendFrame<int32_t> (frame, channels, planar, out);
            break;
        case AV_SAMPLE_FMT_S64:
            appendFrame<int64_t> (frame, channels, planar, out);
            break;
        case AV_SAMPLE_FMT_FLT:
            appendFrame<float> (frame, channels, planar, out);
            break;
        case AV_SAMPLE_FMT_DBL:
            appendFrame<double> (frame, channels, planar, out);
            break;
        default:
            throw Error ("decoder: unsupported sample format " + std::to_string (frame.format));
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

} // namespace

struct AudioReader::Impl
{
    Impl (const std::string& p) : path (p)
    {
        open();
        openCodec();
    }

    /** Decodes until at least one frame is out or the file ends; false at the end. */
    bool read (std::vector<float>& out)
    {
        out.clear();
        out.swap (pending);
        while (out.empty() && ! ended)
        {
            if (receive (out))
                break;
            pump();
        }
        framesRead += out.size() / std::size_t (channels);
        return ! out.empty();
    }

    /** Decodes and drops n frames; the tail of the last block decoded is kept for the next read. */
    void skip (std::size_t n)
    {
        const std::size_t target = framesRead + n, c = std::size_t (channels);
        std::vector<float> block;
        while (framesRead < target && read (block))
            if (framesRead > target)
            {
                pending.assign (block.end() - std::ptrdiff_t ((framesRead - target) * c), block.end());
                framesRead = target;
            }
    }

    void open()
    {
        std::error_code ec;
        if (! std::filesystem::exists (path, ec))
            throw Error (path, "audio file not found");
        if (! std::filesystem::is_regular_file (path, ec))
            throw Error (path, "not a regular file");
        AVFormatContext* raw = nullptr;
        // Local files only: a playlist-like file (HLS, concat, ...) cannot make FFmpeg open anything on the network.
        AVDictionary* options = nullptr;
        av_dict_set (&options, "protocol_whitelist", "file", 0);
        const int opened = avformat_open_input (&raw, path.c_str(), nullptr, &options);
        av_dict_free (&options);
        if (opened < 0)
            throw Error (path, "not a readable audio file (FFmpeg: " + avError (opened) + ")");
        format.reset (raw);
        if (const int rc = avformat_find_stream_info (raw, nullptr); rc < 0)
            throw Error (path, "cannot read stream information (FFmpeg: " + avError (rc) + ")");
    }

    void openCodec()
    {
        const AVCodec* codec = nullptr;
        stream = av_find_best_stream (format.get(), AVMEDIA_TYPE_AUDIO, -1, -1, &codec, 0);
        if (stream < 0 || codec == nullptr)
            throw Error (path,
                         stream == AVERROR_DECODER_NOT_FOUND ? "no decoder for its audio stream" : "no audio stream");
        codecContext.reset (avcodec_alloc_context3 (codec));
        avcodec_parameters_to_context (codecContext.get(), format->streams[stream]->codecpar);
        if (const int rc = avcodec_open2 (codecContext.get(), codec, nullptr); rc < 0)
            throw Error (path, "cannot open the audio decoder (FFmpeg: " + avError (rc) + ")");
        channels = codecContext->ch_layout.nb_channels;
        sampleRate = codecContext->sample_rate;
        if (channels < 1 || sampleRate < 1)
            throw Error (path, "the audio stream has no channel count or sample rate");
    }

    /** Sends the next packet of the stream to the decoder (the end-of-stream flush after the last one). */
    void pump()
    {
        while (! flushed)
        {
            const bool got = av_read_frame (format.get(), packet.get()) >= 0;
            if (got && packet->stream_index != stream)
            {
                av_packet_unref (packet.get());
                continue;
            }
            const int rc = avcodec_send_packet (codecContext.get(), got ? packet.get() : nullptr);
            (void) rc; // a corrupt packet is skipped, as ffmpeg does
            if (got)
                av_packet_unref (packet.get());
            flushed = ! got;
            return;
        }
        ended = true;
    }

    /** Converts the decoder's next frame into out; false when it has none ready. */
    bool receive (std::vector<float>& out)
    {
        if (avcodec_receive_frame (codecContext.get(), frame.get()) < 0)
            return false;
        if (frame->ch_layout.nb_channels != channels || frame->sample_rate != sampleRate)
            throw Error (path, "the audio stream changes its channel count or rate mid-stream");
        out.resize (std::size_t (frame->nb_samples) * std::size_t (channels));
        convertFrame (*frame, channels, out.data());
        av_frame_unref (frame.get());
        return true;
    }

    std::string path;
    std::unique_ptr<AVFormatContext, FormatCloser> format;
    std::unique_ptr<AVCodecContext, CodecCloser> codecContext;
    std::unique_ptr<AVPacket, PacketFree> packet { av_packet_alloc() };
    std::unique_ptr<AVFrame, FrameFree> frame { av_frame_alloc() };
    int stream = -1, channels = 0, sampleRate = 0;
    bool flushed = false, ended = false;
    std::size_t framesRead = 0;
    std::vector<float> pending; ///< frames decoded by skip() past its target, returned by the next read()
};

AudioReader::AudioReader (const std::string& path) : impl (std::make_unique<Impl> (path)) {}
AudioReader::~AudioReader() = default;
AudioReader::AudioReader (AudioReader&&) noexcept = default;
AudioReader& AudioReader::operator= (AudioReader&&) noexcept = default;
int AudioReader::sampleRate() const
{
    return impl->sampleRate;
}
int AudioReader::channels() const
{
    return impl->channels;
}
const std::string& AudioReader::path() const
{
    return impl->path;
}
std::size_t AudioReader::framesRead() const
{
    return impl->framesRead;
}
bool AudioReader::read (std::vector<float>& interleaved)
{
    return impl->read (interleaved);
}
void AudioReader::skip (std::size_t frames)
{
    impl->skip (frames);
}

double AudioReader::durationSeconds() const
{
    const auto duration = impl->format->duration;
    return duration > 0 ? double (duration) / AV_TIME_BASE : 0.0;
}

void mixBlockToMono (const std::vector<float>& interleaved, int channels, std::vector<float>& mono)
{
    const auto c = std::size_t (channels), frames = interleaved.size() / c;
    mono.resize (frames);
    for (std::size_t i = 0; i < frames; ++i)
        mono[i] = channelMean (interleaved.data() + i * c, c);
}

namespace
{
/** Every block of the reader appended to samples, interleaved or (mono) as the channel mean, with room reserved for
    the container's duration (at most 64 M values: a corrupt header's duration, rate or channel count must not
    allocate gigabytes before any audio is decoded, as one did in tests/fuzz); throws for zero-length audio. */
void readAll (AudioReader& reader, std::vector<float>& samples, bool mono)
{
    const double seconds = reader.durationSeconds();
    const double values = (seconds + 1.0) * reader.sampleRate() * (mono ? 1 : reader.channels());
    if (seconds > 0.0 && values < double (1 << 26))
        samples.reserve (std::size_t (values));
    std::vector<float> block, mixed;
    while (reader.read (block))
    {
        if (mono)
            mixBlockToMono (block, reader.channels(), mixed);
        const auto& add = mono ? mixed : block;
        samples.insert (samples.end(), add.begin(), add.end());
    }
    if (reader.framesRead() == 0)
        throw Error (reader.path(), "contains no audio samples (zero-length audio)");
}
} // namespace

AudioBuffer decodeAudio (const std::string& path)
{
    AudioReader reader (path);
    AudioBuffer audio;
    audio.sampleRate = reader.sampleRate();
    audio.channels = reader.channels();
    readAll (reader, audio.samples, false);
    return audio;
}

MonoAudio mixToMono (const AudioBuffer& audio)
{
    MonoAudio mono;
    mono.sampleRate = audio.sampleRate;
    mono.sourceChannels = audio.channels;
    mixBlockToMono (audio.samples, audio.channels, mono.samples);
    return mono;
}

MonoAudio decodeMono (const std::string& path)
{
    AudioReader reader (path);
    MonoAudio mono;
    mono.sampleRate = reader.sampleRate();
    mono.sourceChannels = reader.channels();
    readAll (reader, mono.samples, true);
    return mono;
}

} // namespace ictus
