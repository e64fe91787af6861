#pragma once

#include "CaptureFifo.h"
#include "HostTempoMap.h"

#include <juce_audio_basics/juce_audio_basics.h>

#include <cstdint>
#include <mutex>
#include <vector>

namespace ictus
{

/** The captured audio filed by host timeline position: mono at the model's 22.05 kHz, up to an hour.
    A block played again replaces what was there (and marks the place changed when it differs); a jump or a
    rate change starts a new segment; blocks without a playing transport continue a free-running timeline. */
class CaptureTimeline
{
public:
    static constexpr int rate = 22050;                                     ///< the timeline's sample rate
    static constexpr int hop = 245;                                        ///< samples per mel frame (90 Hz)
    static constexpr std::int64_t maxSamples = std::int64_t (rate) * 3600; ///< one hour

    /** Files one popped block (called by the capture writer only). */
    void file (const CaptureBlock& block, const float* samples);

    /** The end of the furthest captured audio, in timeline samples. */
    std::int64_t end() const;

    /** The earliest sample re-captured with different audio since the last call, or -1 when none. */
    std::int64_t takeChangedFrom();

    /** Whether takeChangedFrom() would report a change now (it is left to report it). */
    bool hasChanged() const;

    /** How many times anything was filed (for idle detection). */
    std::uint64_t revision() const;

    /** Seconds since audio was last filed (a stopped host's silence is not; infinite before any). */
    double secondsSinceAudio() const;

    /** A copy of [start, start + count) (silence where nothing was captured). */
    std::vector<float> copy (std::int64_t start, std::int64_t count) const;

    /** The host's beats and bars in [fromSeconds, toSeconds) of the timeline, from the tempo, time signature and
        position of the playing blocks filed there (kept in the cache file too); none where the host gave none. */
    BeatGrid hostBeats (double fromSeconds, double toSeconds) const;

    /** The captured audio's envelope over [fromSeconds, toSeconds) in lows.size() equal buckets: each bucket's lowest
        and highest sample (0 where nothing was captured). Cheap enough for the message thread: it reads the
        minimum and maximum kept per hop as the audio is filed, never the samples (an hour: 324,000 hops). */
    void overview (double fromSeconds, double toSeconds, std::vector<float>& lows, std::vector<float>& highs) const;

    /** Blocks dropped because they lay beyond an hour. */
    std::int64_t overflowed() const;

    /** Forgets everything. */
    void clear();

    /** Writes the audio and the host's tempo map to a cache file (atomically); false on failure. */
    bool save (const juce::File& file) const;

    /** Reads a cache file written by save(); false (timeline unchanged) when missing or invalid. */
    bool load (const juce::File& file);

private:
    struct Segment
    {
        bool active = false;
        bool positioned = false;
        double originSeconds = 0.0;
        double hostRate = 0.0;
        double filterDelay = 0.0;    // host samples the low-pass delays low frequencies
        std::int64_t hostCount = 0;  // host samples filed in this segment
        std::int64_t nextOutput = 0; // next timeline sample to produce
        std::int64_t warmupEnd = 0;  // changes before this are ignored (filter start-up)
        std::vector<float> pending;  // recent host samples, pending[0] is host index pendingStart
        std::int64_t pendingStart = 0;
        juce::IIRFilter lowpass[2];
    };

    void startSegment (double originSeconds, double hostRate, bool positioned);
    void appendFiltered (const float* samples, int n);
    void produceOutputs();
    void writeSample (std::int64_t k, float value);
    double segmentEndSeconds() const;
    std::int64_t endLocked() const;
    void resizeStorage (std::size_t samples);
    void rebuildEnvelope();

    mutable std::mutex lock;
    std::vector<float> audio;
    std::vector<std::uint8_t> covered;  // one flag per hop
    std::vector<float> hopLow, hopHigh; // per hop: the lowest and highest sample written (the envelope)
    Segment seg;
    HostTempoMap tempo;
    std::int64_t furthest = 0, received = 0, changedFrom = -1, dropped = 0;
    std::uint64_t revisions = 0;
    double lastAudioMs = -1.0; // when audio was last filed (juce::Time::getMillisecondCounterHiRes), -1: never
};

} // namespace ictus
