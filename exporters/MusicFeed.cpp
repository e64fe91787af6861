#include "MusicFeed.h"

#include "VideoEncoder.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cmath>

namespace ictus
{

MusicFeed::MusicFeed (const VideoAudio& m, const std::string& video) : videoPath (video), memory (m)
{
    if (memory.samples == nullptr || memory.frames == 0)
        return;
    check (memory.channels, memory.sampleRate);
    channelCount = memory.channels;
    rate = memory.sampleRate;
    checkFinite (memory.samples, memory.frames * std::size_t (memory.channels), 0);
}

MusicFeed::MusicFeed (const std::string& audioPath, double startSeconds, const std::string& video)
    : videoPath (video), reader (std::make_unique<AudioReader> (audioPath))
{
    check (reader->channels(), reader->sampleRate());
    reader->skip (std::size_t (std::llround (std::max (0.0, startSeconds) * reader->sampleRate())));
    if (! reader->read (block))
        throw Error (audioPath,
                     reader->framesRead() == 0 ? "contains no audio samples (zero-length audio)"
                                               : "no audio after the start",
                     "audio after " + std::to_string (startSeconds) + " s",
                     std::to_string (reader->framesRead() / double (reader->sampleRate())) + " s of audio");
    channelCount = reader->channels();
    rate = reader->sampleRate();
    checkFinite (block.data(), block.size(), 0);
}

void MusicFeed::check (int channels, int sampleRate) const
{
    if (channels < 1 || channels > 64)
        throw Error (videoPath, "bad audio channel count", "1 to 64", std::to_string (channels));
    if (sampleRate < 8000 || sampleRate > 384000)
        throw Error (videoPath, "bad audio sample rate", "8000 to 384000 Hz", std::to_string (sampleRate));
}

void MusicFeed::checkFinite (const float* samples, std::size_t count, std::size_t firstFrame) const
{
    for (std::size_t i = 0; i < count; ++i)
        if (! std::isfinite (samples[i]))
            throw Error (videoPath, "audio has a non-finite sample at frame "
                                        + std::to_string (firstFrame + i / std::size_t (channelCount)));
}

bool MusicFeed::nextBlock()
{
    offset = 0;
    if (! reader->read (block))
        return false;
    checkFinite (block.data(), block.size(), fed);
    return true;
}

void MusicFeed::feedUpTo (std::size_t end, video::Mp4Encoder& encoder)
{
    const auto c = std::size_t (channelCount);
    if (! reader)
    {
        end = std::min (end, memory.frames);
        if (end > fed)
            encoder.addAudio (memory.samples + fed * c, end - fed);
        fed = std::max (fed, end);
        return;
    }
    while (fed < end && (offset < block.size() / c || nextBlock()))
    {
        const std::size_t n = std::min (end - fed, block.size() / c - offset);
        encoder.addAudio (block.data() + offset * c, n);
        offset += n;
        fed += n;
    }
}

} // namespace ictus
