// A lossy codec round trip in memory (libavcodec's MP3 / AAC encoders and their decoders), aligned with the input.
#include "synth/Codec.h"

#include "audio/Resampler.h"
#include "ictus/Error.h"

extern "C"
{
#include <libavcodec/avcodec.h>
#include <libavutil/channel_layout.h>
#include <libavutil/log.h>
#include <libavutil/mem.h>
#include <libavutil/opt.h>
}

#include <algorithm>
#include <array>
#include <string>

namespace ictus::synth
{

const char* codecName (LossyCodec codec)
{
    switch (codec)
    {
        case LossyCodec::mp3:
            return "mp3";
        case LossyCodec::aac:
            return "aac";
        case LossyCodec::none:
            break;
    }
    return "none";
}

namespace
{

void checkAv (int result, const std::string& what)
{
    if (result < 0)
    {
        char text[AV_ERROR_MAX_STRING_SIZE] {};
        av_strerror (result, text, sizeof (text));
        throw Error ("lossy codec: " + what + " (" + text + ")");
    }
}

/** The FFmpeg objects of one round trip, freed together. */
struct Contexts
{
    AVCodecContext* encoder = nullptr;
    AVCodecContext* decoder = nullptr;
    AVFrame* frame = nullptr;
    AVFrame* decoded = nullptr;
    AVPacket* packet = nullptr;
    int64_t skippedByDecoder =
        0; ///< priming the encoder marked on its packets (AV_PKT_DATA_SKIP_SAMPLES): the decoder drops it

    ~Contexts()
    {
        avcodec_free_context (&encoder);
        avcodec_free_context (&decoder);
        av_frame_free (&frame);
        av_frame_free (&decoded);
        av_packet_free (&packet);
    }
};

/** An opened encoder (encoder == nullptr) or a decoder for what `encoder` writes (its extradata copied). */
AVCodecContext* openCodec (const AVCodec* codec, int rate, int kbps, const AVCodecContext* encoder)
{
    AVCodecContext* c = avcodec_alloc_context3 (codec);
    ictus::check (c != nullptr, "lossy codec: out of memory");
    c->sample_rate = rate;
    av_channel_layout_default (&c->ch_layout, 2);
    if (encoder != nullptr && encoder->extradata_size > 0)
    {
        c->extradata =
            static_cast<uint8_t*> (av_mallocz (std::size_t (encoder->extradata_size) + AV_INPUT_BUFFER_PADDING_SIZE));
        ictus::check (c->extradata != nullptr, "lossy codec: out of memory");
        std::copy (encoder->extradata, encoder->extradata + encoder->extradata_size, c->extradata);
        c->extradata_size = encoder->extradata_size;
    }
    if (encoder == nullptr)
    {
        c->sample_fmt = AV_SAMPLE_FMT_FLTP;
        c->bit_rate = int64_t (kbps) * 1000;
        c->time_base = { 1, rate };
        if (codec->id == AV_CODEC_ID_AAC)
            av_opt_set (c->priv_data, "aac_coder", "fast", 0); // the default two-loop search costs ~4x the CPU
    }
    const int opened = avcodec_open2 (c, codec, nullptr);
    if (opened < 0)
        avcodec_free_context (&c);
    checkAv (opened, std::string ("cannot open ") + codec->name + " at " + std::to_string (rate) + " Hz");
    return c;
}

/** Appends what the decoder has ready to out (planar or packed float). */
void receiveDecoded (Contexts& x, std::array<std::vector<float>, 2>& out)
{
    while (true)
    {
        const int got = avcodec_receive_frame (x.decoder, x.decoded);
        if (got == AVERROR (EAGAIN) || got == AVERROR_EOF)
            return;
        checkAv (got, "decoding failed");
        const auto format = AVSampleFormat (x.decoded->format);
        ictus::check (format == AV_SAMPLE_FMT_FLTP || format == AV_SAMPLE_FMT_FLT,
                      "lossy codec: the decoder gives no float samples");
        const int channels = x.decoded->ch_layout.nb_channels;
        for (int c = 0; c < 2; ++c)
            for (int i = 0; i < x.decoded->nb_samples; ++i)
            {
                const int source = std::min (c, channels - 1);
                const auto* data = reinterpret_cast<const float*> (
                    x.decoded->extended_data[format == AV_SAMPLE_FMT_FLTP ? source : 0]);
                out[std::size_t (c)].push_back (format == AV_SAMPLE_FMT_FLTP ? data[i] : data[i * channels + source]);
            }
        av_frame_unref (x.decoded);
    }
}

/** Sends a frame (nullptr: the end) to the encoder and every packet it gives back through the decoder. */
void encode (Contexts& x, AVFrame* frame, std::array<std::vector<float>, 2>& out)
{
    checkAv (avcodec_send_frame (x.encoder, frame), "encoding failed");
    while (true)
    {
        const int got = avcodec_receive_packet (x.encoder, x.packet);
        if (got == AVERROR (EAGAIN))
            return;
        if (got == AVERROR_EOF)
        {
            checkAv (avcodec_send_packet (x.decoder, nullptr), "decoding failed");
            receiveDecoded (x, out);
            return;
        }
        checkAv (got, "encoding failed");
        std::size_t size = 0;
        if (const uint8_t* skip = av_packet_get_side_data (x.packet, AV_PKT_DATA_SKIP_SAMPLES, &size);
            skip != nullptr && size >= 4)
            x.skippedByDecoder +=
                int64_t (skip[0]) | int64_t (skip[1]) << 8 | int64_t (skip[2]) << 16 | int64_t (skip[3]) << 24;
        checkAv (avcodec_send_packet (x.decoder, x.packet), "decoding failed");
        av_packet_unref (x.packet);
        receiveDecoded (x, out);
    }
}

} // namespace

namespace
{

bool supportsRate (const AVCodec* codec, int rate)
{
    if (codec->supported_samplerates == nullptr)
        return true;
    for (const int* r = codec->supported_samplerates; *r != 0; ++r)
        if (*r == rate)
            return true;
    return false;
}

/** The round trip at a rate the encoder supports. */
void roundTripAtRate (StereoAudio& audio, const AVCodec* encoder, const AVCodec* decoder, int kbps);

} // namespace

void lossyRoundTrip (StereoAudio& audio, LossyCodec codec, int kbps)
{
    if (codec == LossyCodec::none || audio.left.empty())
        return;
    ictus::check (audio.left.size() == audio.right.size(), "lossy codec: the channels differ in length");
    ictus::check (kbps >= 8 && kbps <= 512, "lossy codec: bit rate must be 8-512 kbit/s");
    const AVCodec* encoder =
        codec == LossyCodec::mp3 ? avcodec_find_encoder_by_name ("libmp3lame") : avcodec_find_encoder (AV_CODEC_ID_AAC);
    ictus::check (encoder != nullptr, std::string ("lossy codec: FFmpeg has no ")
                                          + (codec == LossyCodec::mp3 ? "libmp3lame" : "AAC") + " encoder");
    const AVCodec* decoder = avcodec_find_decoder (encoder->id);
    ictus::check (decoder != nullptr, "lossy codec: FFmpeg has no decoder for " + std::string (encoder->name));
    if (codec == LossyCodec::mp3 && audio.sampleRate < 32000)
        kbps = std::min (kbps, 160); // MPEG-2 layer III's highest rate
    if (supportsRate (encoder, audio.sampleRate))
    {
        roundTripAtRate (audio, encoder, decoder, kbps);
        return;
    }
    // A rate the codec has not: through 48 kHz and back (soxr, no delay), as a transcoded copy would be.
    StereoAudio at48;
    at48.sampleRate = 48000;
    at48.left = resample (audio.left, audio.sampleRate, 48000);
    at48.right = resample (audio.right, audio.sampleRate, 48000);
    roundTripAtRate (at48, encoder, decoder, kbps);
    for (int c = 0; c < 2; ++c)
    {
        std::vector<float>& dst = c == 0 ? audio.left : audio.right;
        std::vector<float> back = resample (c == 0 ? at48.left : at48.right, 48000, audio.sampleRate);
        back.resize (dst.size(), 0.0f);
        for (std::size_t i = 0; i < dst.size(); ++i)
            dst[i] = std::clamp (back[i], -1.0f, 1.0f);
    }
}

namespace
{

void roundTripAtRate (StereoAudio& audio, const AVCodec* encoder, const AVCodec* decoder, int kbps)
{
    if (av_log_get_level() > AV_LOG_WARNING)
        av_log_set_level (AV_LOG_WARNING); // FFmpeg's default level prints the AAC encoder's statistics every time
    Contexts x;
    x.encoder = openCodec (encoder, audio.sampleRate, kbps, nullptr);
    x.decoder = openCodec (decoder, audio.sampleRate, kbps, x.encoder);
    x.frame = av_frame_alloc();
    x.decoded = av_frame_alloc();
    x.packet = av_packet_alloc();
    ictus::check (x.frame && x.decoded && x.packet, "lossy codec: out of memory");
    const int frameSize = x.encoder->frame_size > 0 ? x.encoder->frame_size : 1152;
    x.frame->nb_samples = frameSize;
    x.frame->format = AV_SAMPLE_FMT_FLTP;
    x.frame->sample_rate = audio.sampleRate;
    checkAv (av_channel_layout_copy (&x.frame->ch_layout, &x.encoder->ch_layout), "channel layout");
    checkAv (av_frame_get_buffer (x.frame, 0), "cannot allocate a frame");

    const std::size_t n = audio.left.size();
    std::array<std::vector<float>, 2> out;
    for (std::size_t at = 0; at < n; at += std::size_t (frameSize))
    {
        checkAv (av_frame_make_writable (x.frame), "frame not writable");
        for (int c = 0; c < 2; ++c)
        {
            const std::vector<float>& in = c == 0 ? audio.left : audio.right;
            auto* plane = reinterpret_cast<float*> (x.frame->extended_data[c]);
            for (int i = 0; i < frameSize; ++i)
                plane[i] = at + std::size_t (i) < n ? in[at + std::size_t (i)] : 0.0f; // the last frame padded
        }
        x.frame->pts = int64_t (at);
        encode (x, x.frame, out);
    }
    encode (x, nullptr, out);

    const auto skip = std::size_t (std::max<int64_t> (0, x.encoder->initial_padding - x.skippedByDecoder));
    for (int c = 0; c < 2; ++c)
    {
        std::vector<float>& dst = c == 0 ? audio.left : audio.right;
        const std::vector<float>& src = out[std::size_t (c)];
        for (std::size_t i = 0; i < n; ++i)
            dst[i] = skip + i < src.size() ? std::clamp (src[skip + i], -1.0f, 1.0f) : 0.0f;
    }
}

} // namespace

} // namespace ictus::synth
