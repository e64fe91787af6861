#pragma once

// Conducting music that arrives over time (a plugin capturing its host's audio): the session keeps the streaming mel
// of the timeline, holds the newest half second back as look-ahead while audio keeps coming, follows the host's beats
// when asked and extends the motion so far without a seam. Torch-free, JUCE-free; tested without a host.

#include "ictus/Conductor.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace ictus
{

/** Timeline samples (22.05 kHz) per motion frame (30 fps). */
constexpr int samplesPerMotionFrame = layout::sampleRate / layout::motionFps;

/** The captured audio a session reads: mono 22.05 kHz from the timeline's start up to `end`. */
struct SessionAudio
{
    std::int64_t end = 0; ///< timeline samples available
    /** Reads [start, start + count) (silence where nothing was captured). */
    std::function<std::vector<float> (std::int64_t start, std::int64_t count)> read;
    /** The host's beats in [from, to) seconds of the timeline (none where the host gave no tempo); may be empty. */
    std::function<BeatGrid (double from, double to)> hostBeats;
    /** The earliest sample captured again with other audio since the previous call (-1: none): anything derived from
        the audio there (the mel the session keeps) is stale, even beyond the motion so far. */
    std::int64_t changedFrom = -1;
    /** The motion is being conducted again over audio the session has heard (a take refined once the host stopped):
        only changedFrom tells of changed audio, and the mel is kept. false: motion cut back beyond the look-ahead
        means the audio there changed, and the mel is made again from the start. */
    bool reconducting = false;
};

/**
    One piece conducted as its audio arrives, on one Conductor. Call extend from one thread (a background worker);
    the Conductor may be shared with other sessions (calls on every Conductor in the process are serialized).
*/
class ConductorSession
{
public:
    /** While audio keeps coming, the newest half second of it is only context (its beats, the music features), not
        yet conducted. bench_lookahead (session 29, extensions in whole windows), 48 synthetic clips of 20 s extended
        every 0.25 s as the plugin's worker does, the bundled model, BC to the true beats: 0.603 / 0.533 with half a
        second, 0.582 / 0.527 with a second (the default until session 29), 0.569 / 0.524 with none (-0.035 +- 0.018
        against half a second); conducted in one shot 0.636 / 0.556. When no audio came for 300 ms (the host
        stopped), the rest is made. */
    static constexpr int defaultLookaheadFrames = layout::motionFps / 2;

    /** A session on a loaded model (which must outlive it), holding lookaheadFrames (0..90) back while audio comes. */
    explicit ConductorSession (Conductor& conductor, int lookaheadFrames = defaultLookaheadFrames);

    ~ConductorSession();

    /** Returns `sofar` (raw motion, 30 fps) extended toward targetFrames for the audio, leaving its frames as they
        are; returns what it has (at least sofar) when cancel becomes true. `followHostBeats`: a model that follows
        beats takes the host's (when it gives at least two) instead of finding them. A guidance the model was not
        trained for is left out (a plugin's knob applies to the models that have it). progress gets 0..1. */
    Motion extend (const Motion& sofar, const SessionAudio& audio, int targetFrames, const Request& request,
                   bool followHostBeats, const GenerateProgress& progress = {},
                   const std::atomic<bool>* cancel = nullptr);

    /** The beats and bars (seconds from the timeline's start) the frames of the last extend call follow. */
    BeatGrid followedBeats() const;

    /** Audio samples the session's mel has been fed in all (a restart feeds them again; for tests and benchmarks). */
    std::int64_t melSamplesHeard() const;

    /** The motion frames held back as look-ahead while audio keeps coming. */
    int lookaheadFrames() const { return lookahead; }

private:
    struct State;
    Conductor& conductor;
    int lookahead;
    std::unique_ptr<State> state;
};

} // namespace ictus
