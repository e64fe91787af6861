#pragma once

// The torch-free facade of the engine for the JUCE plugin and the CLI: load a model, turn mel frames into
// conductor motion (any length), continue a piece as more audio arrives. libtorch is used only in the .cpp.

#include "core/Types.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace ictus
{

/** How to sample motion: DDIM steps, classifier-free guidance, noise, seed and long-form windowing. */
struct GenerateOptions
{
    int steps = 50;          ///< DDIM steps on the respaced schedule, 1..1000 (the reference uses 1000)
    float guidance = 1.0f;   ///< classifier-free guidance scale; 1 = plain conditional sampling (one call per step)
    float guidanceLow = 0.0f, guidanceHigh = 1.0f; ///< guidance only where t / 1000 lies in [low, high] (a limited
                                                   ///< interval); conditional sampling at the other steps
    float eta = 0.0f;        ///< DDIM eta: 0 = deterministic given the seed, 1 = DDPM-like noise
    uint64_t seed = 0;       ///< the same seed, mel and options give the same motion on the same machine
    bool trailing = false;   ///< respacing: false = evenly spaced steps including t = 0, true = trailing (from 999)
    int windowFrames = 0;    ///< long-form window in motion frames; 0 = the model's trained window
    int overlapFrames = 0;   ///< frames each window shares with the previous one; 0 = a quarter of the window
    int untilFrame = 0;      ///< generate motion only up to this frame (0 = as far as the mel goes); the mel beyond it
                             ///< is look-ahead: the beats there are found and the music features see it
    bool faithfulPositions = false; ///< B2 faithful: windows up to the whole position table (the reference samples
                                    ///< 60 s = 1800 frames at once, rows 900+ untrained); fixed: the trained window
    BeatGrid beats; ///< the music's beats (and bars) from the mel's start (a DAW's tempo map, a beat file): a
                    ///< beat-phase model follows them; none = the model finds the beats
    bool holdFraming = true; ///< one camera across the piece: each window's body kept at the width and height of all the motion
                             ///< before it (false: each window framed as the model draws it)
    bool bfloat16 = true; ///< the denoiser's stylization products in bfloat16 where the CPU multiplies it natively
                          ///< (nativeBfloat16): a conditional call ~20 % faster, the motion within ~1e-3 of
                          ///< float32's; false (or any other CPU): float32 throughout, as the reference
};

/** The guidance scale to use with a model trained for guidance when the user names none. Chosen on the bundled
    model's val split (as shown): BC 0.663 against 0.635 at 1.5 and 0.667 at 2.5, FGD 10.2 against 10.8 and 11.4,
    Diversity 98 % of the ground truth's (105 % at 2.5). */
constexpr float suggestedGuidance = 2.0f;

/** Called from the generating thread with the fraction done, 0..1 (monotonic, at least once per window). */
using GenerateProgress = std::function<void (double)>;

/** What a loaded model is: its identity and the limits of generation. */
struct ConductorInfo
{
    std::string modelId;        ///< a readable id: kind and name from the checkpoint (or the imported file's name)
    std::string modelHash;      ///< hex SHA-256 of the checkpoint file's bytes
    int maxWindowFrames = 0;    ///< the longest window generated at once (trained window, <= position table)
    bool supportsGuidance = false; ///< trained with whole-sample condition dropout (otherwise guidance != 1 is refused)
    bool followsBeats = false;  ///< conditioned on the beat phase, so GenerateOptions::beats steers it
};

/** The guidance to use when the user names none: suggestedGuidance for a model trained for guidance, else 1. */
inline float defaultGuidance (const ConductorInfo& info)
{
    return info.supportsGuidance ? suggestedGuidance : 1.0f;
}

/**
    A loaded Diffusion-Conductor model that generates 30 fps conductor motion from a 90 Hz 128-bin mel.

    Threads: one instance may be used from any one thread at a time (a background worker); calls on the same
    instance from several threads are serialized by an internal mutex. Instances are independent.
    Errors: every failure (bad file, bad input such as an empty mel, NaN/Inf values, a Motion whose size does not
    match its frame count, options out of range) throws ictus::Error with a message saying what was wrong.
    Cancellation: when *cancel becomes true the call stops at the next denoising step and returns the motion of
    the windows already finished (for generate: a prefix, possibly 0 frames; for extend: `sofar` plus the finished
    new windows). Finished frames are final: calling extend with the returned motion continues seamlessly.
*/
class Conductor
{
public:
    /** Loads an Ictus diffusion checkpoint, or imports a reference Diffusion-Conductor .tar on the fly. */
    static std::unique_ptr<Conductor> load (const std::string& checkpointPath);

    ~Conductor();

    /** The model's readable id. */
    std::string modelId() const;

    /** The hex SHA-256 of the checkpoint the model was loaded from. */
    std::string modelHash() const;

    /** Identity and limits of the loaded model. */
    ConductorInfo info() const;

    /** The number of motion frames produced for a mel of this many frames: ceil(melFrames / 3). */
    static int motionFramesFor (int melFrames);

    /** Generates motion for a whole piece of any length (windows with overlaps inpainted at every step). */
    Motion generate (const MelFrames& mel, const GenerateOptions& options, const GenerateProgress& progress = {},
                     const std::atomic<bool>* cancel = nullptr);

    /**
        Continues a piece: `sofar` is motion already generated for the start of `melSoFar` (the whole mel so far,
        from the piece's start). Returns `sofar` unchanged followed by new frames up to motionFramesFor(mel
        frames), or options.untilFrame when that is fewer, the first new window's overlap constrained to the end of
        `sofar` so the join has no seam.
        With an empty `sofar` this equals generate().
        `followed`, when not null, gets the beats (and bars) the new frames follow, found in the same pass, in
        seconds from the mel's start: options.beats when given, else the ones found in the music tracked for this
        call (from 30 s before its first window on; with an empty `sofar`, followedBeats (melSoFar, options) less
        any given beats more than 1 s before the mel's start); none for a model without the beat phase.
    */
    Motion extend (const Motion& sofar, const MelFrames& melSoFar, const GenerateOptions& options,
                   const GenerateProgress& progress = {}, const std::atomic<bool>* cancel = nullptr,
                   BeatGrid* followed = nullptr);

    /** The beats (and bars) a beat-phase model follows for this music: options.beats when given, else the ones it
        finds (its beat network, or librosa's tracker); empty for a model without the beat phase. */
    BeatGrid followedBeats (const MelFrames& mel, const GenerateOptions& options) const;

    struct Impl;

    /** Wraps an engine model (used by load and by tests); not for plugin or CLI code. */
    explicit Conductor (std::unique_ptr<Impl> impl);

private:
    std::unique_ptr<Impl> impl;
};

} // namespace ictus
