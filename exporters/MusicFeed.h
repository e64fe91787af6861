#pragma once

// The music under an MP4 handed to the encoder a video frame at a time: from a buffer in memory, or read from an
// audio file block by block while the video is encoded (an hour of stereo is never decoded into memory whole).

#include "VideoExporter.h"
#include "audio/AudioDecoder.h"

#include <memory>
#include <string>
#include <vector>

namespace ictus
{
namespace video
{
class Mp4Encoder;
}

/** A source of interleaved float music for the video encoder. */
class MusicFeed
{
public:
    /** The music in memory (no music when it has no samples); throws ictus::Error naming `videoPath` for bad rates,
        channel counts or non-finite samples. */
    MusicFeed (const VideoAudio& memory, const std::string& videoPath);

    /** The music of a file from `startSeconds` on, read as the video needs it; throws ictus::Error naming the
        file when it does not decode or has no audio after `startSeconds`. */
    MusicFeed (const std::string& audioPath, double startSeconds, const std::string& videoPath);

    /** Whether there is music to encode. */
    bool present() const { return channelCount > 0; }

    /** Channels of the music (0: none). */
    int channels() const { return channelCount; }

    /** Sample frames per second of the music. */
    int sampleRate() const { return rate; }

    /** Hands the encoder the music's sample frames before `end` (counted from the music's start) not handed yet. */
    void feedUpTo (std::size_t end, video::Mp4Encoder& encoder);

private:
    void check (int channels, int sampleRate) const;
    void checkFinite (const float* samples, std::size_t count, std::size_t firstFrame) const;
    bool nextBlock();

    std::string videoPath;
    VideoAudio memory;
    std::unique_ptr<AudioReader> reader;
    std::vector<float> block; ///< the file's current block, from `offset` frames on not handed yet
    std::size_t offset = 0, fed = 0;
    int channelCount = 0, rate = 0;
};

} // namespace ictus
