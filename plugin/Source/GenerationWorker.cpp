#include "GenerationWorker.h"

#include "ictus/Presentation.h"

#include <algorithm>
#include <limits>

namespace ictus
{
namespace
{
/** Appends the grid's beats in [from, to) seconds to `out`, with their bars when the grid has them. */
void appendBeats (BeatGrid& out, const BeatGrid& grid, double from, double to)
{
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
        if (grid.seconds[i] >= from && grid.seconds[i] < to)
        {
            out.seconds.push_back (grid.seconds[i]);
            if (grid.hasBars())
                out.indexInBar.push_back (grid.indexInBar[i]), out.beatsPerBar.push_back (grid.beatsPerBar[i]);
        }
}

/** The beats of motion whose frames before `fromFrame` followed `before` and the frames from there to `toFrame`
    followed `after`; bars only when every beat has them. */
BeatGrid joinedBeats (const BeatGrid& before, const BeatGrid& after, int fromFrame, int toFrame)
{
    const double from = double (fromFrame) / layout::motionFps, to = double (toFrame) / layout::motionFps;
    BeatGrid out;
    appendBeats (out, before, -std::numeric_limits<double>::infinity(), from);
    appendBeats (out, after, from, to);
    if (! out.hasBars())
        out.indexInBar.clear(), out.beatsPerBar.clear();
    return out;
}

/** The first `frames` frames of a motion. */
Motion leading (const Motion& m, int frames)
{
    return { frames, { m.xy.begin(), m.xy.begin() + std::ptrdiff_t (frames) * layout::joints * 2 } };
}
} // namespace

// "Ictus worker": Linux names a thread only with 15 characters or fewer (what debuggers and top show).
GenerationWorker::GenerationWorker (CaptureTimeline& t, GeneratorFactory f, std::unique_ptr<MotionGenerator> initial)
    : juce::Thread ("Ictus worker"), timeline (t), factory (std::move (f)), generator (std::move (initial)),
      current (std::make_shared<const Motion>()), presented (current), beats (std::make_shared<const BeatGrid>())
{
    modelInfo = generator != nullptr ? generator->info() : ModelInfo { "none", {}, {} };
    stat.text = "Listening";
}

GenerationWorker::~GenerationWorker()
{
    stop();
}

void GenerationWorker::start()
{
    cancel = false;
    if (! isThreadRunning())
        startThread (juce::Thread::Priority::low);
}

void GenerationWorker::stop()
{
    signalThreadShouldExit();
    cancel = true;
    notify();
    // Waited for, never killed: every call ends within a sampling step once cancelled (a model load within a second),
    // and a thread killed inside the engine could leave its model lock held, stopping every other instance.
    for (int seconds = 1; ! waitForThreadToExit (1000); ++seconds)
        if (seconds == 10)
            juce::Logger::writeToLog ("Ictus: the worker is still finishing its model call after 10 s");
}

void GenerationWorker::requestModel (const std::string& path)
{
    {
        std::lock_guard<std::mutex> guard (lock);
        pendingModel = path;
        stat.notice = "Loading model " + path;
    }
    cancel = true;
    notify();
}

void GenerationWorker::setSettings (const GenerationSettings& s)
{
    std::lock_guard<std::mutex> guard (lock);
    applySettings (s);
}

void GenerationWorker::pollSettings()
{
    // Read and applied under one lock: a state restored between a read and its use (setSettings, then setMotion
    // on the message thread) would otherwise be overwritten by the stale read and the restored motion dropped.
    std::lock_guard<std::mutex> guard (lock);
    if (settingsSource)
        applySettings (settingsSource());
}

void GenerationWorker::applySettings (const GenerationSettings& s)
{
    auto asUsed = s;
    if (! modelInfo.usesGuidance)
        asUsed.guidance = settings.guidance; // a knob the model does not read changes no motion
    const bool same = asUsed == settings;
    settings = s;
    if (same)
        return;
    restartRequested = true;
    cancel = true;
    notify();
}

void GenerationWorker::setMotion (Motion m, BeatGrid followed)
{
    auto shown = std::make_shared<const Motion> (presentMotion (m, Presentation {})); // outside the lock
    std::lock_guard<std::mutex> guard (lock);
    store (std::make_shared<const Motion> (std::move (m)), std::move (shown),
           std::make_shared<const BeatGrid> (std::move (followed)), -1);
    if (settingsSource)
        settings = settingsSource(); // the motion belongs to the parameters as they are now, not as last polled
    usedSettings = settings;
    restartRequested = false;
    ++epoch;
}

void GenerationWorker::regenerateAll()
{
    std::lock_guard<std::mutex> guard (lock);
    restartRequested = true;
    cancel = true;
    notify();
}

std::shared_ptr<const Motion> GenerationWorker::motion() const
{
    std::lock_guard<std::mutex> guard (lock);
    return current;
}

std::shared_ptr<const Motion> GenerationWorker::presentedMotion() const
{
    std::lock_guard<std::mutex> guard (lock);
    return presented;
}

std::shared_ptr<const BeatGrid> GenerationWorker::followedBeats() const
{
    std::lock_guard<std::mutex> guard (lock);
    return beats;
}

std::pair<std::shared_ptr<const Motion>, std::shared_ptr<const BeatGrid>>
GenerationWorker::motionAndBeats (bool presentedToo) const
{
    std::lock_guard<std::mutex> guard (lock);
    return { presentedToo ? presented : current, beats };
}

WorkerStatus GenerationWorker::status() const
{
    std::lock_guard<std::mutex> guard (lock);
    auto s = stat;
    s.progress = progress.load();
    return s;
}

bool GenerationWorker::audioCameSince (std::int64_t heard) const
{
    return timeline.end() > heard || timeline.hasChanged();
}

bool GenerationWorker::refinesDrafts() const
{
    std::lock_guard<std::mutex> guard (lock);
    return modelInfo.refinesStreams && settings.refine;
}

int GenerationWorker::refineFrom() const
{
    std::lock_guard<std::mutex> guard (lock);
    return modelInfo.refinesStreams && settings.refine ? drafts : -1;
}

bool GenerationWorker::refinementComing() const
{
    if (status().state == WorkerStatus::State::error)
        return false;
    if (refiningNow.load())
        return true;
    return refinePending.load() && refineFrom() >= 0 && timeline.secondsSinceAudio() >= quietSeconds;
}

int GenerationWorker::draftFrom() const
{
    std::lock_guard<std::mutex> guard (lock);
    return drafts;
}

ModelInfo GenerationWorker::model() const
{
    std::lock_guard<std::mutex> guard (lock);
    return modelInfo;
}

void GenerationWorker::setState (WorkerStatus::State state, const std::string& text)
{
    std::lock_guard<std::mutex> guard (lock);
    stat.state = state;
    stat.text = text;
}

void GenerationWorker::run()
{
    while (! threadShouldExit())
    {
        loadRequestedModel();
        pollSettings();
        bool worked = false;
        try
        {
            worked = generateStep();
        }
        catch (const std::exception& e)
        {
            refiningNow = false; // tried again at the next step, if still wanted
            setState (WorkerStatus::State::error, std::string ("Generation failed: ") + e.what());
        }
        catch (...)
        {
            refiningNow = false;
            setState (WorkerStatus::State::error, "Generation failed: unknown error");
        }
        if (! worked)
            wait (100);
    }
}

void GenerationWorker::loadRequestedModel()
{
    std::optional<std::string> path;
    {
        std::lock_guard<std::mutex> guard (lock);
        std::swap (path, pendingModel);
    }
    if (! path)
        return;
    cancel = false;
    try
    {
        auto loaded = factory ? factory (*path) : nullptr;
        if (loaded == nullptr)
            throw std::runtime_error ("no model loader is available");
        generator = std::move (loaded);
        std::lock_guard<std::mutex> guard (lock);
        modelInfo = generator->info();
        stat.notice = "Loaded model " + modelInfo.id;
        restartRequested = true;
    }
    catch (const std::exception& e)
    {
        std::lock_guard<std::mutex> guard (lock);
        stat.notice = "Model refused: " + std::string (e.what()) + " (still using " + modelInfo.id + ")";
    }
    catch (...)
    {
        std::lock_guard<std::mutex> guard (lock);
        stat.notice = "Model refused: unknown error (still using " + modelInfo.id + ")";
    }
}

int GenerationWorker::framesToKeep (std::shared_ptr<const Motion>& have, std::shared_ptr<const BeatGrid>& haveBeats,
                                    std::uint64_t& startedEpoch, int& haveDrafts)
{
    const auto changed = timeline.takeChangedFrom();
    if (changed >= 0)
        unreadChange = unreadChange < 0 ? changed : std::min (unreadChange, changed);
    std::lock_guard<std::mutex> guard (lock);
    have = current, haveBeats = beats, startedEpoch = epoch, haveDrafts = drafts; // one snapshot: a setMotion in
                                                                                  // between cannot pair them
    const int currentFrames = have->frames;
    if (restartRequested)
    {
        restartRequested = false;
        usedSettings = settings;
        return 0;
    }
    if (changed >= 0)
        return std::min (currentFrames, int (changed / samplesPerMotionFrame));
    return currentFrames;
}

void GenerationWorker::noteGrowth (int targetFrames)
{
    if (targetFrames != lastTarget)
        lastTarget = targetFrames, grewAt = juce::Time::getMillisecondCounterHiRes();
}

Motion GenerationWorker::callGenerator (const Motion& sofar, std::int64_t audioEnd, int targetFrames,
                                        std::int64_t heard)
{
    const bool again = heard >= 0;
    const AudioSpan span { audioEnd,
                           [this] (std::int64_t start, std::int64_t count) { return timeline.copy (start, count); },
                           [this] (double from, double to) { return timeline.hostBeats (from, to); }, unreadChange,
                           again };
    cancel = false;
    GenerationSettings s;
    {
        std::lock_guard<std::mutex> guard (lock);
        s = usedSettings = settings;
        if (threadShouldExit() || pendingModel || restartRequested)
            cancel = true; // a request that raced with the reset in framesToKeep still cancels
    }
    progress = 0.0f;
    const auto onProgress = [this, again, heard] (float p)
    {
        progress = p;
        if (again && audioCameSince (heard))
            cancel = true; // the host plays on or captures a part again: that first, the take refined at the next stop
    };
    auto result = generator->extend (sofar, span, targetFrames, s, onProgress, cancel);
    unreadChange = -1;
    progress = 1.0f;
    if (result.frames < sofar.frames || result.xy.size() != std::size_t (result.frames) * layout::joints * 2)
        throw std::runtime_error ("the generator returned malformed motion");
    return result;
}

bool GenerationWorker::generateStep()
{
    std::shared_ptr<const Motion> have;
    std::shared_ptr<const BeatGrid> haveBeats;
    std::uint64_t started = 0;
    int draft = -1;
    const int keep = framesToKeep (have, haveBeats, started, draft);
    const int target = int (timeline.end() / samplesPerMotionFrame);
    noteGrowth (target);
    if (generator == nullptr || target <= keep)
    {
        refinePending = generator != nullptr && keep == have->frames && draft >= 0 && draft < have->frames
                        && refineDelay.load() >= 0.0 && refinesDrafts(); // all it waits for is the host's stop
        if (keep < have->frames)
            publish (leading (*have, keep), joinedBeats (*haveBeats, {}, keep, keep), keep, started,
                     draft < keep ? draft : -1);
        else if (const auto refined = refineStep (have, haveBeats, started, draft); refined != Refined::nothing)
            return refined == Refined::step;
        setState (WorkerStatus::State::ready, target > 0 ? "Ready" : "Listening");
        return false;
    }
    refinement.reset(); // audio came or changed: the stream goes on, refined when the host stops again
    refiningNow = false;
    refinePending = false;
    const int chunkEnd = std::min (target, keep + 20 * layout::motionFps);
    {
        std::lock_guard<std::mutex> guard (lock);
        stat.state = WorkerStatus::State::generating;
        stat.behindSeconds = double (target - keep) / layout::motionFps;
        stat.text = "Generating, " + juce::String (stat.behindSeconds, 1).toStdString() + " s behind";
    }
    auto result = callGenerator (leading (*have, keep), std::int64_t (chunkEnd) * samplesPerMotionFrame, chunkEnd, -1);
    const bool progressed = result.frames > keep;
    framesProduced += result.frames - keep;
    auto followed = joinedBeats (*haveBeats, generator->followedBeats(), keep, result.frames);
    const bool drafted = progressed && result.frames - keep < draftFrames;
    publish (std::move (result), std::move (followed), target, started,
             draft >= 0 && draft < keep ? draft : (drafted ? keep : -1));
    return progressed; // no new frames (the mel needs more audio): wait for it
}

GenerationWorker::Refined GenerationWorker::refineStep (const std::shared_ptr<const Motion>& have,
                                                        const std::shared_ptr<const BeatGrid>& haveBeats,
                                                        std::uint64_t startedEpoch, int draft)
{
    const double delay = refineDelay.load();
    const bool idle = delay >= 0.0 && juce::Time::getMillisecondCounterHiRes() - grewAt >= delay * 1000.0;
    refiningNow = generator != nullptr && draft >= 0 && draft < have->frames && idle && refinesDrafts();
    if (! refiningNow)
        return Refined::nothing;
    if (! refinement || refinement->of != have)
        refinement = Refinement { have, leading (*have, draft), {}, draft };
    auto& r = *refinement;
    const int chunkEnd = std::min (have->frames, r.made.frames + refineFrames);
    setState (WorkerStatus::State::generating,
              "Refining, " + juce::String (double (have->frames - r.made.frames) / layout::motionFps, 1).toStdString()
                  + " s to go");
    // The audio the stream was conducted over (its frames'), not the few samples after them: more audio than the
    // session has heard would start its finished mel again from the timeline's start.
    const auto heard = timeline.end();
    const auto upTo = std::min (heard, std::int64_t (have->frames) * samplesPerMotionFrame);
    auto result = callGenerator (r.made, upTo, chunkEnd, heard);
    if (audioCameSince (heard))
    {
        refiningNow = false;
        return Refined::step; // audio came (the call was cancelled): conduct it now, without the idle wait
    }
    if (result.frames == r.made.frames)
        return Refined::waiting; // the generator waits to see the stream end: try again after the pause
    framesProduced += result.frames - r.made.frames;
    r.beats = joinedBeats (r.beats, generator->followedBeats(), r.made.frames, result.frames);
    r.made = std::move (result);
    if (r.made.frames < have->frames)
        return Refined::step;
    auto followed = joinedBeats (*haveBeats, r.beats, r.from, r.made.frames);
    auto made = std::move (r.made);
    refinement.reset();
    publish (std::move (made), std::move (followed), have->frames, startedEpoch, -1);
    refiningNow = false;
    return Refined::step;
}

void GenerationWorker::publish (Motion m, BeatGrid followed, int targetFrames, std::uint64_t startedEpoch, int draft)
{
    auto shown = std::make_shared<const Motion> (
        presentMotion (m, Presentation {})); // before the lock: readers never wait for it
    auto grid = std::make_shared<const BeatGrid> (std::move (followed));
    std::lock_guard<std::mutex> guard (lock);
    if (startedEpoch != epoch)
        return; // the motion was replaced (restored state) while this step ran
    store (std::make_shared<const Motion> (std::move (m)), std::move (shown), std::move (grid), draft);
    stat.behindSeconds = double (std::max (0, targetFrames - current->frames)) / layout::motionFps;
}

void GenerationWorker::store (std::shared_ptr<const Motion> motion, std::shared_ptr<const Motion> shown,
                              std::shared_ptr<const BeatGrid> followed, int draft)
{
    current = std::move (motion);
    presented = std::move (shown);
    beats = std::move (followed);
    drafts = draft;
    stat.motionFrames = current->frames;
}

} // namespace ictus
