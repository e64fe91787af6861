#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace ictus
{

/** Decoded audio with its channels kept interleaved (frame-major: L R L R ...), at the file's own rate. */
struct AudioBuffer
{
    std::vector<float> samples; ///< frames() * channels values, nominally in [-1, 1]
    int sampleRate = 0;         ///< samples per second per channel
    int channels = 0;           ///< channel count of the source

    /** The number of sample frames (samples per channel). */
    std::size_t frames() const { return channels > 0 ? samples.size() / std::size_t (channels) : 0; }

    /** The duration in seconds. */
    double seconds() const { return sampleRate > 0 ? double (frames()) / sampleRate : 0.0; }
};

/** Decoded audio mixed to one channel (the channel mean, as librosa does), at the file's own rate. */
struct MonoAudio
{
    std::vector<float> samples; ///< one value per sample frame
    int sampleRate = 0;         ///< samples per second
    int sourceChannels = 0;     ///< how many channels the file had before the mix

    /** The duration in seconds. */
    double seconds() const { return sampleRate > 0 ? double (samples.size()) / sampleRate : 0.0; }
};

/** Decodes the first audio stream of any file FFmpeg reads (wav, flac, mp3, ogg, m4a ...), channels interleaved.
    Throws ictus::Error naming the file for a missing or unreadable file, no audio stream, or zero-length audio. */
AudioBuffer decodeAudio (const std::string& path);

/** Decodes like decodeAudio and mixes to mono by the channel mean. Same errors. */
MonoAudio decodeMono (const std::string& path);

/** The channel mean of interleaved audio. */
MonoAudio mixToMono (const AudioBuffer& audio);

/** The channel mean of one interleaved block, into mono (resized to the block's frames). */
void mixBlockToMono (const std::vector<float>& interleaved, int channels, std::vector<float>& mono);

/** Reads the first audio stream of a file block by block (interleaved float at the file's own rate), so that a long
    file never has to be in memory whole. The constructor throws like decodeAudio for a missing, unreadable or
    audio-less file; read() throws when the stream changes its rate or channel count. */
class AudioReader
{
public:
    /** Opens the file and its audio decoder. */
    explicit AudioReader (const std::string& path);
    ~AudioReader();
    AudioReader (AudioReader&&) noexcept;
    AudioReader& operator= (AudioReader&&) noexcept;

    /** Replaces `interleaved` with the next decoded block (one codec frame, typically 1024 to 4608 sample frames);
        false, with `interleaved` empty, at the end of the stream. */
    bool read (std::vector<float>& interleaved);

    /** Decodes and drops the next `frames` sample frames (fewer at the end of the stream): the next read() starts
        exactly after them. */
    void skip (std::size_t frames);

    /** The stream's sample rate. */
    int sampleRate() const;

    /** The stream's channel count. */
    int channels() const;

    /** The container's duration estimate in seconds (0 when it has none). */
    double durationSeconds() const;

    /** Sample frames returned by read() so far. */
    std::size_t framesRead() const;

    /** The file being read. */
    const std::string& path() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl;
};

} // namespace ictus
