#include "VideoEncoder.h"

#include "ictus/Error.h"

extern "C"
{
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/audio_fifo.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <vector>

namespace ictus::video
{

namespace
{
std::string avError (int code)
{
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror (code, text, sizeof (text));
    return text;
}

/** AAC's standard sampling rates; others are resampled to 48 kHz. */
int aacRate (int rate)
{
    for (int r : { 96000, 88200, 64000, 48000, 44100, 32000, 24000, 22050, 16000, 12000, 11025, 8000 })
        if (r == rate)
            return rate;
    return 48000;
}
} // namespace

struct Mp4Encoder::State
{
    std::string shown;
    EncoderSettings settings;
    AVFormatContext* format = nullptr;
    AVCodecContext* video = nullptr;
    AVCodecContext* audio = nullptr;
    AVStream* videoStream = nullptr;
    AVStream* audioStream = nullptr;
    SwsContext* sws = nullptr;
    SwrContext* swr = nullptr;
    AVAudioFifo* fifo = nullptr;
    AVFrame* videoFrame = nullptr;
    AVFrame* audioFrame = nullptr;
    AVPacket* packet = nullptr;
    long long framesWritten = 0;
    long long audioSent = 0;  ///< samples given to the AAC encoder
    long long audioTotal = 0; ///< samples the audio stream must hold (the video's duration)
    int outRate = 0;
    bool headerWritten = false;

    void check (int code, const std::string& what) const
    {
        if (code < 0)
            throw Error (shown, what + ": " + avError (code));
    }

    void checkPointer (const void* p, const std::string& what) const
    {
        if (p == nullptr)
            throw Error (shown, what);
    }

    void openVideo()
    {
        const AVCodec* codec = avcodec_find_encoder_by_name ("libx264");
        checkPointer (codec, "FFmpeg has no libx264 encoder");
        video = avcodec_alloc_context3 (codec);
        video->width = settings.width;
        video->height = settings.height;
        video->time_base = { 1, settings.fps };
        video->framerate = { settings.fps, 1 };
        video->pix_fmt = AV_PIX_FMT_YUV420P;
        video->color_primaries = AVCOL_PRI_BT709;
        video->color_trc = AVCOL_TRC_BT709;
        video->colorspace = AVCOL_SPC_BT709;
        video->color_range = AVCOL_RANGE_MPEG;
        video->thread_count = 0;
        if (format->oformat->flags & AVFMT_GLOBALHEADER)
            video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        av_opt_set (video->priv_data, "preset", settings.preset.c_str(), 0);
        av_opt_set (video->priv_data, "crf", std::to_string (settings.crf).c_str(), 0);
        check (avcodec_open2 (video, codec, nullptr), "cannot open the H.264 encoder");
        videoStream = avformat_new_stream (format, nullptr);
        checkPointer (videoStream, "cannot add the video stream");
        videoStream->time_base = video->time_base;
        videoStream->avg_frame_rate = video->framerate;
        check (avcodec_parameters_from_context (videoStream->codecpar, video), "video stream parameters");
        videoFrame = av_frame_alloc();
        videoFrame->format = AV_PIX_FMT_YUV420P;
        videoFrame->width = settings.width;
        videoFrame->height = settings.height;
        check (av_frame_get_buffer (videoFrame, 0), "cannot allocate a video frame");
        sws = sws_getContext (settings.width, settings.height, AV_PIX_FMT_BGRA, settings.width, settings.height,
                              AV_PIX_FMT_YUV420P, SWS_POINT, nullptr, nullptr, nullptr);
        checkPointer (sws, "cannot convert BGRA to yuv420p");
        const int* bt709 = sws_getCoefficients (SWS_CS_ITU709);
        sws_setColorspaceDetails (sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    }

    void openAudio()
    {
        const AVCodec* codec = avcodec_find_encoder (AV_CODEC_ID_AAC);
        checkPointer (codec, "FFmpeg has no AAC encoder");
        audio = avcodec_alloc_context3 (codec);
        outRate = aacRate (settings.audioInputRate);
        const int channels = std::min (settings.audioChannels, 2);
        av_channel_layout_default (&audio->ch_layout, channels);
        audio->sample_rate = outRate;
        audio->sample_fmt = AV_SAMPLE_FMT_FLTP;
        audio->bit_rate = settings.audioBitrate;
        audio->time_base = { 1, outRate };
        if (format->oformat->flags & AVFMT_GLOBALHEADER)
            audio->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        av_opt_set (audio->priv_data, "aac_coder", "fast", 0); // the default two-loop search costs ~4x the CPU
        check (avcodec_open2 (audio, codec, nullptr), "cannot open the AAC encoder");
        audioStream = avformat_new_stream (format, nullptr);
        checkPointer (audioStream, "cannot add the audio stream");
        audioStream->time_base = audio->time_base;
        check (avcodec_parameters_from_context (audioStream->codecpar, audio), "audio stream parameters");
        AVChannelLayout inLayout;
        av_channel_layout_default (&inLayout, settings.audioChannels);
        check (swr_alloc_set_opts2 (&swr, &audio->ch_layout, AV_SAMPLE_FMT_FLTP, outRate, &inLayout, AV_SAMPLE_FMT_FLT,
                                    settings.audioInputRate, 0, nullptr),
               "cannot set up the audio resampler");
        av_channel_layout_uninit (&inLayout);
        check (swr_init (swr), "cannot set up the audio resampler");
        fifo = av_audio_fifo_alloc (AV_SAMPLE_FMT_FLTP, channels, 4096);
        checkPointer (fifo, "cannot allocate the audio queue");
        audioFrame = av_frame_alloc();
        audioTotal = (long long) std::llround (double (settings.totalFrames) * outRate / settings.fps);
    }

    /** Sends a frame (or nullptr to flush) and writes every packet the encoder gives back. */
    void encode (AVCodecContext* codec, AVStream* stream, AVFrame* frame)
    {
        check (avcodec_send_frame (codec, frame), "encoding failed");
        while (true)
        {
            const int got = avcodec_receive_packet (codec, packet);
            if (got == AVERROR (EAGAIN) || got == AVERROR_EOF)
                return;
            check (got, "encoding failed");
            av_packet_rescale_ts (packet, codec->time_base, stream->time_base);
            packet->stream_index = stream->index;
            check (av_interleaved_write_frame (format, packet), "cannot write to the file");
        }
    }

    /** Encodes queued audio in encoder-sized frames; with `all`, the last partial frame too. */
    void drainAudio (bool all)
    {
        const int frameSize = audio->frame_size > 0 ? audio->frame_size : 1024;
        while (audioSent < audioTotal)
        {
            const int want = int (std::min<long long> (frameSize, audioTotal - audioSent));
            const int available = av_audio_fifo_size (fifo);
            if (available < want && ! (all && available > 0))
                return;
            const int count = std::min (want, available);
            av_frame_unref (audioFrame);
            audioFrame->nb_samples = count;
            audioFrame->format = AV_SAMPLE_FMT_FLTP;
            audioFrame->sample_rate = outRate;
            check (av_channel_layout_copy (&audioFrame->ch_layout, &audio->ch_layout), "audio layout");
            check (av_frame_get_buffer (audioFrame, 0), "cannot allocate an audio frame");
            av_audio_fifo_read (fifo, reinterpret_cast<void**> (audioFrame->data), count);
            audioFrame->pts = audioSent;
            audioSent += count;
            encode (audio, audioStream, audioFrame);
        }
    }

    void pushResampled (const float* input, int frames)
    {
        const int capacity = swr_get_out_samples (swr, frames);
        if (capacity <= 0)
            return;
        std::vector<std::vector<float>> planes (std::size_t (audio->ch_layout.nb_channels),
                                                std::vector<float> (std::size_t (capacity)));
        std::vector<uint8_t*> pointers;
        for (auto& plane : planes)
            pointers.push_back (reinterpret_cast<uint8_t*> (plane.data()));
        const uint8_t* in = reinterpret_cast<const uint8_t*> (input);
        const int got = swr_convert (swr, pointers.data(), capacity, input != nullptr ? &in : nullptr, frames);
        check (got, "audio resampling failed");
        if (got > 0)
            check (av_audio_fifo_write (fifo, reinterpret_cast<void**> (pointers.data()), got), "audio queue");
    }

    void padAudioWithSilence()
    {
        const long long missing = audioTotal - audioSent - av_audio_fifo_size (fifo);
        if (missing <= 0)
            return;
        std::vector<std::vector<float>> planes (std::size_t (audio->ch_layout.nb_channels),
                                                std::vector<float> (std::size_t (missing), 0.0f));
        std::vector<void*> pointers;
        for (auto& plane : planes)
            pointers.push_back (plane.data());
        check (av_audio_fifo_write (fifo, pointers.data(), int (missing)), "audio queue");
    }

    ~State()
    {
        if (format != nullptr && format->pb != nullptr)
            avio_closep (&format->pb);
        avformat_free_context (format);
        avcodec_free_context (&video);
        avcodec_free_context (&audio);
        sws_freeContext (sws);
        swr_free (&swr);
        if (fifo != nullptr)
            av_audio_fifo_free (fifo);
        av_frame_free (&videoFrame);
        av_frame_free (&audioFrame);
        av_packet_free (&packet);
    }
};

Mp4Encoder::Mp4Encoder (const std::string& path, const std::string& shownPath, const EncoderSettings& settings)
    : state (std::make_unique<State>())
{
    if (av_log_get_level() == AV_LOG_INFO)
        av_log_set_level (AV_LOG_WARNING); // FFmpeg's default level prints x264's statistics on every export
    State& s = *state;
    s.shown = shownPath;
    s.settings = settings;
    s.check (avformat_alloc_output_context2 (&s.format, nullptr, "mp4", path.c_str()), "cannot create an MP4");
    s.packet = av_packet_alloc();
    s.openVideo();
    if (settings.audioChannels > 0)
        s.openAudio();
    s.check (avio_open (&s.format->pb, path.c_str(), AVIO_FLAG_WRITE), "cannot open for writing");
    AVDictionary* options = nullptr;
    av_dict_set (&options, "movflags", "+faststart", 0);
    const int written = avformat_write_header (s.format, &options);
    av_dict_free (&options);
    s.check (written, "cannot write the MP4 header");
    s.headerWritten = true;
}

Mp4Encoder::~Mp4Encoder() = default;

void Mp4Encoder::addVideoFrame (const std::uint8_t* bgra, int stride)
{
    State& s = *state;
    s.check (av_frame_make_writable (s.videoFrame), "video frame");
    const uint8_t* planes[1] = { bgra };
    const int strides[1] = { stride };
    sws_scale (s.sws, planes, strides, 0, s.settings.height, s.videoFrame->data, s.videoFrame->linesize);
    s.videoFrame->pts = s.framesWritten++;
    s.encode (s.video, s.videoStream, s.videoFrame);
}

void Mp4Encoder::addAudio (const float* interleaved, std::size_t frames)
{
    State& s = *state;
    if (s.audio == nullptr || frames == 0)
        return;
    s.pushResampled (interleaved, int (frames));
    s.drainAudio (false);
}

void Mp4Encoder::finish()
{
    State& s = *state;
    if (s.audio != nullptr)
    {
        s.pushResampled (nullptr, 0);
        s.padAudioWithSilence();
        s.drainAudio (true);
        s.encode (s.audio, s.audioStream, nullptr);
    }
    s.encode (s.video, s.videoStream, nullptr);
    s.check (av_write_trailer (s.format), "cannot finish the MP4");
    s.check (avio_closep (&s.format->pb), "cannot close the file");
}

} // namespace ictus::video
