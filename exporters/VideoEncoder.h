#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

/** An MP4 writer on FFmpeg's libraries (internal to the video exporter). */
namespace ictus::video
{

/** What the encoder is asked to write. */
struct EncoderSettings
{
    int width = 1280, height = 720, fps = 30;
    long long totalFrames = 0; ///< video frames that will be written (the audio is cut or padded to their duration)
    int crf = 20;
    std::string preset = "superfast";
    int audioChannels = 0;  ///< 0: no audio stream
    int audioInputRate = 0; ///< the rate of the samples given to addAudio
    int audioBitrate = 192000;
};

/** H.264 + AAC into an MP4 with +faststart; frames in BGRA (ARGB32 little-endian), audio interleaved float. */
class Mp4Encoder
{
public:
    /** Opens the file (format mp4 whatever its name) and writes the header; throws ictus::Error naming `shownPath`.
        Lowers FFmpeg's global log level from its default (info) to warning, so encoders do not print statistics. */
    Mp4Encoder (const std::string& path, const std::string& shownPath, const EncoderSettings& settings);
    ~Mp4Encoder();

    /** Encodes the next video frame. */
    void addVideoFrame (const std::uint8_t* bgra, int stride);

    /** Queues interleaved input audio (any amount; it is resampled and encoded up to the video's time). */
    void addAudio (const float* interleaved, std::size_t frames);

    /** Pads or cuts the audio to the video's duration, flushes both encoders and writes the trailer. */
    void finish();

private:
    struct State;
    std::unique_ptr<State> state;
};

} // namespace ictus::video
