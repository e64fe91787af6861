#pragma once

#include "HostPosition.h"

#include <juce_audio_basics/juce_audio_basics.h>

#include <atomic>
#include <memory>
#include <mutex>

namespace ictus
{

/** The Standalone's file player: an audio file decoded into memory, played by the audio thread without locks or
    allocation, with its own transport (the file position) standing in for a host play head. */
class StandalonePlayer
{
public:
    ~StandalonePlayer();

    /** Decodes a file and resamples it to deviceRate (blocking: call off the audio and message threads).
        Returns an empty string, or why the file could not be played. */
    juce::String load (const juce::File& file, double deviceRate);

    /** Starts or resumes playing. */
    void play() { playing = loaded(); }

    /** Pauses. */
    void stop() { playing = false; }

    /** Goes back to the start. */
    void rewind() { position = 0; }

    /** Moves the play position to a moment of the file (clamped to it); playing or not, it plays on from there. */
    void seek (double seconds);

    /** Whether a file is loaded. */
    bool loaded() const { return current.load() != nullptr; }

    /** Whether it is playing. */
    bool isPlaying() const { return playing.load(); }

    /** The play position in seconds. */
    double positionSeconds() const;

    /** The file's length in seconds (0 when none). */
    double lengthSeconds() const { return length.load(); }

    /** Audio thread: when playing, replaces the buffer's audio with the file's and fills position; false otherwise. */
    bool render (juce::AudioBuffer<float>& buffer, HostPosition& position) noexcept;

private:
    struct Track
    {
        juce::AudioBuffer<float> audio;
        double rate = 0.0;
    };

    std::atomic<Track*> current { nullptr };
    std::atomic<bool> inUse { false }, playing { false };
    std::atomic<std::int64_t> position { 0 };
    std::atomic<double> length { 0.0 }, rate { 0.0 };
    std::mutex loadLock;
};

} // namespace ictus
