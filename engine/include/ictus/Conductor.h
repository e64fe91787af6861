#pragma once

// The engine's front door, torch-free: load a model, then conduct an audio file, samples or a mel in one call
// (Conductor::generate), or music that arrives over time (ictus/ConductorSession.h). Every option of generation and
// its default is in Request; the motion comes back as presented and as the model made it, with the beats it followed.

#include "ictus/Types.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ictus
{

/** The guidance scale to use with a model trained for guidance when the request names none. Chosen on the bundled
    model's val split (as shown): BC 0.663 against 0.635 at 1.5 and 0.667 at 2.5, FGD 10.2 against 10.8 and 11.4,
    Diversity 98 % of the ground truth's (105 % at 2.5). */
constexpr float suggestedGuidance = 2.0f;

/** The DDIM steps of a request that names none, with a model that is not distilled. */
constexpr int defaultSteps = 50;

/** What to conduct and how: every option of generation with its default, validated by the Conductor in one place. */
struct Request
{
    // The music
    double start = 0.0;    ///< the excerpt's start in seconds (audio input; a mel is conducted whole)
    double duration = 0.0; ///< the excerpt's length in seconds, 0 = to the end (audio input)
    BeatGrid beats; ///< beats (and bars) to follow, seconds from the audio's start (a beat file, a DAW's tempo map),
                    ///< at least two after the excerpt's start; none = the model finds them (only for a model
                    ///< that follows beats: ConductorInfo::followsBeats)

    // Sampling
    std::optional<int> steps; ///< DDIM steps on the respaced schedule, 1..1000 (the reference uses 1000); none: a
                              ///< distilled model's own schedule, else defaultSteps
    std::optional<float> guidance; ///< classifier-free guidance scale in [0, 20] (1 = none: one call per step); none:
                                   ///< suggestedGuidance for a model trained for guidance, else 1
    float guidanceLow = 0.0f, guidanceHigh = 1.0f; ///< guidance only where t / 1000 lies in [low, high] (a limited
                                                   ///< interval); conditional sampling at the other steps
    std::vector<int> alwaysGuided; ///< keypoints (0-12) guided at every step, outside the interval too ({7, 9}: the
                                   ///< left arm, so that a limited interval lowers the beat arm but keeps its reach)
    float eta = 0.0f;        ///< DDIM eta in [0, 1]: 0 = deterministic given the seed, 1 = DDPM-like noise
    uint64_t seed = 0;       ///< the same seed, music and options give the same motion on the same machine
    bool bfloat16 = true;    ///< the fast arithmetic: the denoiser's stylization products in bfloat16 where the CPU
                             ///< multiplies it natively (nativeBfloat16): a conditional call ~20 % faster, the motion
                             ///< within ~1e-3 of float32's; and the music encoder in channels-last layout (twice as
                             ///< fast, within float rounding); false: float32 throughout in the reference's layout,
                             ///< as the reference computes
    bool holdFraming = true; ///< one camera across the piece: each window's body kept at the width and height of all
                             ///< the motion before it (false: each window framed as the model draws it)
    int overlapFrames = 0;   ///< frames each long-form window shares with the previous one; 0 = a quarter of the window

    // How the motion is presented (Result::motion)
    bool smooth = true;    ///< Savitzky-Golay smoothing, window 19, order 5 (the reference renderer's)
    bool holdLimbs = true; ///< then arms and face at their mean lengths, as a rigid rig shows them

    // Rarely changed
    bool trailing = false; ///< respacing: false = evenly spaced steps including t = 0, true = trailing (from 999)
    int windowFrames = 0;  ///< long-form window in motion frames; 0 = the model's trained window
    bool faithfulPositions = false; ///< B2 faithful: windows up to the whole position table (the reference samples
                                    ///< 60 s = 1800 frames at once, rows 900+ untrained); fixed: the trained window
    int untilFrame = 0; ///< generate motion only up to this frame (0 = as far as the music goes); the music beyond
                        ///< it is look-ahead: the beats there are found and the music features see it
};

/** Called from the generating thread with the fraction done, 0..1 (monotonic, at least once per window). */
using GenerateProgress = std::function<void (double)>;

/** Music ready to conduct: the mel of an excerpt and where the excerpt lies in its audio. */
struct Music
{
    MelFrames mel;        ///< 90 Hz, 128 bins, from the excerpt's start
    double start = 0.0;   ///< the excerpt's start in the audio, seconds
    double seconds = 0.0; ///< the excerpt's length as read (less than asked when the audio ends early)
};

/** What a generation made. */
struct Result
{
    Motion motion;  ///< as presented (Request::smooth, holdLimbs): what `ictus generate` writes and the plugin shows
    Motion raw;     ///< as the model made it
    int steps = 0;  ///< the denoising steps taken per window
    BeatGrid beats; ///< the beats and bars the motion follows, seconds from the excerpt's start as the motion's frames
                    ///< (add Music::start for the audio's time); none for a model without the beat phase
    float guidance = 1.0f; ///< the guidance conducted at (a distilled model's: the one in its weights)
};

/** What a loaded model is: its identity and the limits of generation. */
struct ConductorInfo
{
    std::string modelId;           ///< a readable id: kind and name from the checkpoint (or the imported file's name)
    std::string modelHash;         ///< hex SHA-256 of the checkpoint file's bytes
    int maxWindowFrames = 0;       ///< the longest window generated at once (trained window, <= position table)
    bool supportsGuidance = false; ///< trained with whole-sample condition dropout (otherwise guidance != 1 is refused)
    bool followsBeats = false;     ///< conditioned on the beat phase, so Request::beats steers it
    int ownSteps = 0; ///< a distilled model's number of steps, taken when a request names none (0: not distilled)
    float foldedGuidance = 1.0f; ///< a distilled model's guidance, held in its weights (a request may name only it)
    float foldedLow = 0.0f, foldedHigh = 1.0f; ///< the steps (t / 1000) where that guidance was folded in
    std::vector<int> foldedAlwaysGuided;       ///< and the keypoints where it was folded in at every step
};

/** The bundled default model: $ICTUS_DEFAULT_MODEL, else default.ictus where the program or plugin that holds the
    engine was installed or built (a .vst3's Contents/Resources, beside a Standalone, build/../resources/models,
    ../share/ictus); ictus::Error naming the places looked in when there is none. */
std::string defaultModelPath();

/**
    A loaded Diffusion-Conductor model that generates 30 fps conductor motion from music.

    Threads: an instance may be used from any thread. Loading and every call that runs the model take one lock for
    the whole process, so calls on all instances (two plugin instances' workers) run one at a time: libtorch's and
    OpenBLAS's thread pools are the process's, and two callers at once could hang OpenBLAS's pthreads build. A call
    waiting for another's to end stops waiting when cancelled.
    Errors: every failure (bad file, bad input such as an empty mel, NaN/Inf values, a Motion whose size does not
    match its frame count, options out of range) throws ictus::Error with a message saying what was wrong.
    Cancellation: when *cancel becomes true the call stops at the next denoising step (or stops waiting for the
    lock) and returns the motion of
    the windows already finished (for generate: a prefix, possibly 0 frames; for extend: `sofar` plus the finished
    new windows). Finished frames are final: calling extend with the returned motion continues seamlessly.
*/
class Conductor
{
public:
    /** Loads an Ictus diffusion checkpoint, or imports a reference Diffusion-Conductor .tar on the fly; an empty
        path loads the bundled default model (defaultModelPath). */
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

    /** The guidance a request is conducted at with this model (its own, else the model's default; a distilled
        model's is the one in its weights); ictus::Error when the model cannot conduct at the guidance asked. */
    float guidanceFor (const Request& request) const;

    /** Throws ictus::Error for the first option of the request this model cannot conduct (generate's own check). */
    void validate (const Request& request) const;

    /** The denoising steps a request gets with this model: its own, else the model's (ConductorInfo::ownSteps) or
        defaultSteps. */
    int stepsFor (const Request& request) const;

    /** The music of request's excerpt of an audio file FFmpeg reads (decoded block by block: only the excerpt is
        held); ictus::Error when the audio ends before the excerpt's start. */
    static Music listen (const std::string& audioPath, const Request& request);

    /** The music of request's excerpt of mono samples at any sample rate (resampled to 22.05 kHz). */
    static Music listen (const std::vector<float>& samples, double sampleRate, const Request& request);

    /** Conducts music: the whole excerpt, in windows with overlaps inpainted at every step. */
    Result generate (const Music& music, const Request& request, const GenerateProgress& progress = {},
                     const std::atomic<bool>* cancel = nullptr);

    /** listen, then generate. */
    Result generate (const std::string& audioPath, const Request& request, const GenerateProgress& progress = {},
                     const std::atomic<bool>* cancel = nullptr);

    /** listen to mono samples at any rate, then generate. */
    Result generate (const std::vector<float>& samples, double sampleRate, const Request& request,
                     const GenerateProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

    /** Conducts a whole mel (request.start and duration must be 0). */
    Result generate (const MelFrames& mel, const Request& request, const GenerateProgress& progress = {},
                     const std::atomic<bool>* cancel = nullptr);

    /**
        Continues a piece (the streaming path under ConductorSession): `sofar` is raw motion already generated for the
        start of `melSoFar` (the whole mel so far, from the piece's start). Returns `sofar` unchanged followed by new
        raw frames up to motionFramesFor(mel frames), or request.untilFrame when that is fewer, the first new window's
        overlap constrained to the end of `sofar` so the join has no seam. With an empty `sofar` this is generate's
        raw motion. `followed`, when not null, gets the beats (and bars) the new frames follow, found in the same
        pass, in seconds from the mel's start: request.beats when given, else the ones found in the music tracked for
        this call (from 30 s before its first window on; with an empty `sofar`, followedBeats (melSoFar, request)
        less any given beats more than 1 s before the mel's start); none for a model without the beat phase.
    */
    Motion extend (const Motion& sofar, const MelFrames& melSoFar, const Request& request,
                   const GenerateProgress& progress = {}, const std::atomic<bool>* cancel = nullptr,
                   BeatGrid* followed = nullptr);

    /** The beats (and bars) a beat-phase model follows for this music, seconds from the mel's start: request.beats
        when given, else the ones it finds (its beat network, or librosa's tracker); empty for a model without the
        beat phase. */
    BeatGrid followedBeats (const MelFrames& mel, const Request& request) const;

    struct Impl;

    /** Wraps an engine model (used by load and by tests); not for plugin or CLI code. */
    explicit Conductor (std::unique_ptr<Impl> impl);

private:
    std::unique_ptr<Impl> impl;
};

} // namespace ictus
