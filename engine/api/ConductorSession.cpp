#include "ictus/ConductorSession.h"

#include "audio/StreamingMel.h"
#include "ictus/Error.h"

#include <algorithm>
#include <chrono>
#include <string>

namespace ictus
{

/** The streaming mel of the timeline and what it has been fed; recomputed from the start only when audio it already
    used was captured again. */
struct ConductorSession::State
{
    using Clock = std::chrono::steady_clock;

    StreamingMel streaming;
    MelFrames mel;
    std::int64_t fed = 0, heard = 0;
    bool finished = false;
    Clock::time_point lastAudio = Clock::now();
    BeatGrid followed;

    /** Feeds the streaming mel the audio it has not had; starts it again when audio it had changed (told by the
        caller, or implied by motion cut back beyond the look-ahead when not re-conducting) or when audio comes after it
       was finished. */
    void update (std::int64_t unchangedSamples, const SessionAudio& audio, int lookaheadFrames)
    {
        const auto slack = std::int64_t (streaming.latencySamples()) + (3 + lookaheadFrames) * samplesPerMotionFrame;
        const bool cutBack = ! audio.reconducting && fed > unchangedSamples + slack;
        const bool changed = (audio.changedFrom >= 0 && audio.changedFrom < fed) || cutBack;
        if (changed || (finished && audio.end > fed))
            streaming.reset(), mel = {}, fed = 0, finished = false;
        const auto count = audio.end - fed;
        if (count <= 0)
            return;
        lastAudio = Clock::now();
        const auto samples = audio.read (fed, count);
        streaming.push (samples.data(), samples.size(), mel);
        fed += count;
        heard += count;
    }

    /** When no audio came for a while (the host stopped), ends the stream so that the last frames, which wait for
        the STFT's and the conducting's look-ahead, are made too; more audio later restarts the mel (cheap: 48 ms
        per minute of audio). */
    void finishWhenIdle()
    {
        if (! finished && fed > 0 && Clock::now() - lastAudio > std::chrono::milliseconds (300))
            streaming.finish (mel), finished = true;
    }
};

ConductorSession::ConductorSession (Conductor& c, int lookaheadFrames)
    : conductor (c), lookahead (lookaheadFrames), state (std::make_unique<State>())
{
    check (lookaheadFrames >= 0 && lookaheadFrames <= 3 * layout::motionFps,
           "conductor session: look-ahead must be 0.." + std::to_string (3 * layout::motionFps) + " frames, got "
               + std::to_string (lookaheadFrames));
}

ConductorSession::~ConductorSession() = default;

namespace
{
/** The host's beats over the mel's span, when there are enough to follow (else the model finds its own). */
BeatGrid hostBeatsOf (const SessionAudio& audio, int melFrames)
{
    if (! audio.hostBeats)
        return {};
    auto grid = audio.hostBeats (0.0, double (melFrames) / layout::melFps);
    return grid.seconds.size() >= 2 ? grid : BeatGrid {};
}
} // namespace

Motion ConductorSession::extend (const Motion& sofar, const SessionAudio& audio, int targetFrames,
                                 const Request& request, bool followHostBeats, const GenerateProgress& progress,
                                 const std::atomic<bool>* cancel)
{
    auto& s = *state;
    s.followed = {};
    s.update (std::int64_t (sofar.frames) * samplesPerMotionFrame, audio, lookahead);
    s.finishWhenIdle();
    const int until = std::min (targetFrames, Conductor::motionFramesFor (s.mel.frames) - (s.finished ? 0 : lookahead));
    if (until <= sofar.frames)
        return sofar;
    const int melFrames = std::min (s.mel.frames, (until + lookahead) * layout::melPerMotion);
    MelFrames prefix; // a copy only when catching up in chunks; while playing the whole mel is the input
    if (melFrames < s.mel.frames)
        prefix = { melFrames,
                   { s.mel.values.begin(), s.mel.values.begin() + std::ptrdiff_t (melFrames) * layout::melBins } };
    const auto& input = melFrames < s.mel.frames ? prefix : s.mel;
    const auto info = conductor.info();
    auto r = request;
    r.untilFrame = until;
    if (! info.supportsGuidance)
        r.guidance.reset();
    r.beats = followHostBeats && info.followsBeats ? hostBeatsOf (audio, input.frames) : BeatGrid {};
    return conductor.extend (sofar, input, r, progress, cancel, &s.followed);
}

std::int64_t ConductorSession::melSamplesHeard() const
{
    return state->heard;
}

BeatGrid ConductorSession::followedBeats() const
{
    return state->followed;
}

} // namespace ictus
