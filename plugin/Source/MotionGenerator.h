#pragma once

#include "ictus/ConductorSession.h"
#include "ictus/Types.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ictus
{

/** The user's generation settings (the plugin's parameters). */
struct GenerationSettings
{
    int steps = 0;                      ///< DDIM steps; 0: the model's own (Request::steps unset)
    float guidance = suggestedGuidance; ///< classifier-free guidance scale (ignored by models not trained for it:
                                        ///< ModelInfo::usesGuidance)
    int seed = 0;                       ///< sampling seed
    bool smoothing = true;  ///< the motion shown and exported smoothed, limbs held (GenerationWorker::presentedMotion)
    bool hostTempo = false; ///< a beat-phase model follows the host's tempo and bars instead of finding the beats
    bool refine = true; ///< once the host stops, a streamed take is conducted again (GenerationWorker; no new motion
                        ///< for a take made in one piece)

    /** Whether two settings give the same motion (smoothing is applied when drawing and exporting, refining after
        a take, not here). */
    bool operator== (const GenerationSettings& o) const
    {
        return steps == o.steps && guidance == o.guidance && seed == o.seed && hostTempo == o.hostTempo;
    }
};

/** What a loaded model is, as saved in the host project. */
struct ModelInfo
{
    std::string id;   ///< a readable name
    std::string hash; ///< content hash of the checkpoint (empty for built-in generators)
    std::string path; ///< where it was loaded from (empty for built-in generators)
    bool usesGuidance = false; ///< the Guidance setting changes its motion (trained for guidance; a distilled
                               ///< model has its guidance in its weights)
    bool refinesStreams = false; ///< once the host stops, its streamed motion is conducted again in whole windows
                                 ///< (a diffusion model: a few frames at a time after the motion so far move less)
};

/** Captured audio handed to a generator: the engine's session audio (mono 22.05 kHz from the timeline's start). */
using AudioSpan = SessionAudio;

/** Turns captured audio into conductor motion, incrementally. Implementations may throw ictus::Error or any
    std::exception: the worker turns every one into a status message. Called from the worker thread only. */
class MotionGenerator
{
public:
    virtual ~MotionGenerator() = default;

    /** The model's identity. */
    virtual ModelInfo info() const = 0;

    /** Returns `sofar` extended to targetFrames frames (30 fps) for the audio, leaving sofar's frames as they are;
        returns what it has (at least sofar) when cancel becomes true. progress gets 0..1. */
    virtual Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames,
                           const GenerationSettings& settings, const std::function<void (float)>& progress,
                           const std::atomic<bool>& cancel) = 0;

    /** The beats and bars (seconds from the timeline's start) that the frames the last extend call added follow,
        at least over those frames (the worker keeps earlier calls' beats before them); none by default: a
        generator that follows no beats. */
    virtual BeatGrid followedBeats() const { return {}; }
};

/** Makes a generator from a checkpoint path; throws with the reason when the file is not a usable model. */
using GeneratorFactory = std::function<std::unique_ptr<MotionGenerator> (const std::string& path)>;

} // namespace ictus
