#pragma once

#include "CaptureTimeline.h"
#include "MotionGenerator.h"

#include <juce_core/juce_core.h>

#include <memory>
#include <mutex>
#include <optional>
#include <utility>

namespace ictus
{

/** What the worker is doing, for the editor's status line. */
struct WorkerStatus
{
    enum class State
    {
        listening,
        generating,
        ready,
        error
    };
    State state = State::listening;
    std::string text;         ///< "Listening", "Generating, 3.2 s behind", "Ready", or the error
    std::string notice;       ///< the last model message (loaded, refused with the reason), may be empty
    float progress = 0.0f;    ///< of the current generation call, 0..1
    double behindSeconds = 0; ///< captured audio without motion yet
    int motionFrames = 0;     ///< frames of motion ready
};

/** The background thread (below audio priority) that extends the motion as captured audio arrives, regenerates
    re-captured sections, refines streamed motion once the host has stopped, and loads models. Every exception from a
    generator becomes a status message. */
class GenerationWorker : private juce::Thread
{
public:
    /** A worker reading timeline; factory makes generators from model files. Starts with `initial`. */
    GenerationWorker (CaptureTimeline& timeline, GeneratorFactory factory, std::unique_ptr<MotionGenerator> initial);

    /** Cancels and joins. */
    ~GenerationWorker() override;

    /** Starts the thread at low priority. */
    void start();

    /** Cancels the current generation and joins the thread, waiting as long as its call takes (never killing it). */
    void stop();

    /** Asks for a model file to be loaded on the worker; a failure keeps the current model. */
    void requestModel (const std::string& path);

    /** New settings; a change regenerates the motion from the start. */
    void setSettings (const GenerationSettings& settings);

    /** Where the worker reads the settings before each step (the plugin's parameters); set before start(). */
    void setSettingsSource (std::function<GenerationSettings()> source) { settingsSource = std::move (source); }

    /** Replaces the motion (restored state) and the beats it follows (empty: unknown), made with the settings the
        source gives now; generation continues after it. */
    void setMotion (Motion motion, BeatGrid followed = {});

    /** Drops the motion so that everything is generated again. */
    void regenerateAll();

    /** The motion ready now (never null). */
    std::shared_ptr<const Motion> motion() const;

    /** That motion as presented (smoothed, limbs held, as `ictus generate` writes it; never null), computed with it
        on this worker, not on the thread that draws it: 0.6 us a frame, 67 ms for an hour. */
    std::shared_ptr<const Motion> presentedMotion() const;

    /** The beats and bars that motion follows, published with it (never null; empty when its generator follows
        none, or for a motion restored without them until it is generated again). Not for the audio thread. */
    std::shared_ptr<const BeatGrid> followedBeats() const;

    /** The motion and the beats it follows, read together (what the host project saves); `presented`: the motion
        as presentedMotion() gives it (what an export writes while smoothing is on). */
    std::pair<std::shared_ptr<const Motion>, std::shared_ptr<const BeatGrid>>
    motionAndBeats (bool presented = false) const;

    /** The status now. */
    WorkerStatus status() const;

    /** The model in use. */
    ModelInfo model() const;

    /** Counts of generation calls made and motion frames produced (for tests and the benchmark). */
    std::int64_t generatedFrames() const { return framesProduced.load(); }

    /** Extensions of fewer new frames than this (6 s) are drafts: while the host plays, each adds a few frames after
        the motion so far, and a diffusion model's motion made so moves less than whole windows of it. */
    static constexpr int draftFrames = 6 * layout::motionFps;

    /** When no audio has come for this long (the host stopped), a model with ModelInfo::refinesStreams conducts the
        drafts again, in extensions of refineFrames (10 s: about 0.5 s each with the bundled model on 2 cores), and
        the motion is replaced once they are all made. Audio arriving after the end or changing a part cancels the
       extension under way (the stream goes on; the refinement starts again at the next stop).
       GenerationSettings::refine off: never. */
    static constexpr double refineAfterSeconds = 1.0;

    /** Frames of each refining extension. */
    static constexpr int refineFrames = 10 * layout::motionFps;

    /** How long no audio must have come before drafts are refined (default refineAfterSeconds; negative: never). */
    void setRefineDelay (double seconds) { refineDelay = seconds; }

    /** The first frame of the motion ready now that a draft made (-1: none; refined or made in whole windows). */
    int draftFrom() const;

    /** Whether the streamed take is being conducted again now (an extension under way, or waiting to see the stream
        end); false once the refined take is published, when audio cancels it or refining is switched off. */
    bool isRefining() const { return refiningNow.load(); }

    /** draftFrom() where those frames are conducted again once the host stops (-1: none, a model that keeps its
        stream, or refining switched off). */
    int refineFrom() const;

    /** Whether the motion shown now is about to be replaced by its refinement without more audio: a refinement under
        way, or the worker's last step found all the audio conducted and drafts to refine, and no audio has come
        for quietSeconds (the host stopped; the refinement starts once refineAfterSeconds have passed). False after
        an error. */
    bool refinementComing() const;

    /** No audio for this long tells refinementComing() that the host has stopped (while it plays, blocks come every
        few milliseconds). */
    static constexpr double quietSeconds = 0.1;

private:
    void run() override;
    void loadRequestedModel();
    void pollSettings();
    void applySettings (const GenerationSettings& s); // lock held
    bool generateStep();
    enum class Refined
    {
        nothing, // no drafts, a model that keeps them, or the host not stopped long enough
        step,    // an extension made (or the refined motion published)
        waiting  // the generator waits to see the stream end
    };
    Refined refineStep (const std::shared_ptr<const Motion>& have, const std::shared_ptr<const BeatGrid>& haveBeats,
                        std::uint64_t startedEpoch, int draft);
    void noteGrowth (int targetFrames);
    // Checked; tells changes. heard >= 0: frames conducted again over audio heard up to there (a refinement), the call
    // cancelled when the timeline grows past it.
    Motion callGenerator (const Motion& sofar, std::int64_t audioEnd, int targetFrames, std::int64_t heard);
    bool refinesDrafts() const; // the model asks for it and the refine setting is on
    bool audioCameSince (std::int64_t heard) const; // past that end, or a part captured again with other music
    int framesToKeep (std::shared_ptr<const Motion>& have, std::shared_ptr<const BeatGrid>& haveBeats,
                      std::uint64_t& startedEpoch, int& haveDrafts);
    void publish (Motion m, BeatGrid beats, int targetFrames, std::uint64_t startedEpoch, int draft);
    void store (std::shared_ptr<const Motion> motion, std::shared_ptr<const Motion> shown,
                std::shared_ptr<const BeatGrid> followed, int draft); // lock held
    void setState (WorkerStatus::State state, const std::string& text);

    CaptureTimeline& timeline;
    GeneratorFactory factory;
    std::function<GenerationSettings()> settingsSource;
    std::unique_ptr<MotionGenerator> generator; // worker thread only (and construction)
    std::int64_t unreadChange = -1; // worker thread only: the earliest changed sample no generator call was told of
    std::atomic<bool> cancel { false };
    std::atomic<std::int64_t> framesProduced { 0 };
    std::atomic<float> progress { 0.0f };
    std::atomic<double> refineDelay { refineAfterSeconds };
    std::atomic<bool> refiningNow { false };
    std::atomic<bool> refinePending { false }; // drafts to refine, waiting only for the host to stop (last step)

    /** A refinement in progress (worker thread only): the motion before the drafts, then what is made again. */
    struct Refinement
    {
        std::shared_ptr<const Motion> of; // the motion being refined (another one ends the refinement)
        Motion made;                      // its frames before the drafts, then the refined ones
        BeatGrid beats;                   // the beats the refined frames follow
        int from = 0;                     // the first frame made again
    };
    std::optional<Refinement> refinement;
    int lastTarget = -1; // worker thread only: the frames the audio asked for at the last step
    double grewAt = 0.0; // worker thread only: when (ms) they last changed

    mutable std::mutex lock;                          // guards everything below
    std::shared_ptr<const Motion> current, presented; // presented: current smoothed and limbs held
    std::shared_ptr<const BeatGrid> beats;            // the beats current follows
    int drafts = -1;                                  // current's first frame a draft made (-1: none)
    std::optional<std::string> pendingModel;
    GenerationSettings settings, usedSettings;
    bool restartRequested = false;
    std::uint64_t epoch = 0; // bumped by setMotion: results of steps begun before are dropped
    WorkerStatus stat;
    ModelInfo modelInfo;
};

} // namespace ictus
