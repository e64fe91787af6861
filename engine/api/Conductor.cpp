#include "api/ConductorImpl.h"

#include "api/DefaultModel.h"
#include "api/RequestRules.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "ictus/Error.h"
#include "ictus/Presentation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <pthread.h>
#include <thread>

namespace ictus
{

std::timed_mutex& inferenceMutex()
{
    static std::timed_mutex m;
    return m;
}

namespace
{
// OpenBLAS's pthread_atfork handler shuts its thread pool down before any fork() in the process; a product under way
// in another thread then waits for the pool's threads forever (exec_blas spinning: a plugin instance's worker and
// every one after it stuck, seen in plugin.vst3 when JUCE forked gsettings for its dark-mode query). So a fork
// first waits for the model call under way to step aside: a cancellable one stops at its next sampling step.
std::atomic<bool> forkWaiting { false };
thread_local int inferenceHeld = 0; // this thread holds inferenceMutex (it may fork itself: never wait for it)
bool lockedForFork = false;         // touched only by the forking thread's handlers

void beforeFork() noexcept
{
    if (inferenceHeld > 0)
        return;
    forkWaiting = true;
    lockedForFork = inferenceMutex().try_lock_for (std::chrono::seconds (5)); // a call that cannot stop: up to 5 s
}

void afterFork() noexcept
{
    if (lockedForFork)
        inferenceMutex().unlock(), lockedForFork = false;
    forkWaiting = false;
}

/** Puts beforeFork first among the process's fork handlers (they run last registered first; OpenBLAS's was
    registered when it loaded). */
void watchForks()
{
    static std::once_flag once;
    std::call_once (once, [] { ::pthread_atfork (beforeFork, afterFork, afterFork); });
}

/** inferenceMutex held by this thread (taken by the caller), for beforeFork. */
struct Held
{
    Held() { ++inferenceHeld; }
    ~Held() { --inferenceHeld; }
    Held (const Held&) = delete;
    Held& operator= (const Held&) = delete;
};
} // namespace

Motion toMotion (const torch::Tensor& xy)
{
    auto c = xy.to (torch::kFloat32).contiguous();
    Motion m;
    m.frames = static_cast<int> (c.size (0));
    m.xy.assign (c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    return m;
}

torch::Tensor fromMotion (const Motion& m)
{
    const size_t width = layout::joints * layout::coords;
    check (m.frames >= 0 && m.xy.size() == size_t (m.frames) * width,
           "motion: " + std::to_string (m.frames) + " frames need "
               + std::to_string (size_t (std::max (m.frames, 0)) * width) + " values, got "
               + std::to_string (m.xy.size()));
    for (float v : m.xy)
        check (std::isfinite (v), "motion: contains NaN or infinite values");
    if (m.frames == 0)
        return torch::zeros ({ 0, int64_t (width) });
    return torch::from_blob (const_cast<float*> (m.xy.data()), { m.frames, int64_t (width) }, torch::kFloat32).clone();
}

void checkMel (const MelFrames& mel)
{
    check (mel.frames > 0, "mel: empty (0 frames): there is no music to conduct");
    check (mel.values.size() == size_t (mel.frames) * layout::melBins,
           "mel: " + std::to_string (mel.frames) + " frames need "
               + std::to_string (size_t (mel.frames) * layout::melBins) + " values, got "
               + std::to_string (mel.values.size()));
    for (size_t i = 0; i < mel.values.size(); ++i)
        if (! std::isfinite (mel.values[i]))
            throw Error ("mel: NaN or infinite value at frame " + std::to_string (i / layout::melBins) + ", bin "
                         + std::to_string (i % layout::melBins));
    check (mel.frames >= MusicEncoderImpl::minFrames, "mel: " + std::to_string (mel.frames)
                                                          + " frames is too short (at least "
                                                          + std::to_string (MusicEncoderImpl::minFrames) + ")");
}

torch::Tensor fromMel (const MelFrames& mel)
{
    checkMel (mel);
    return torch::from_blob (const_cast<float*> (mel.values.data()), { mel.frames, layout::melBins }, torch::kFloat32)
        .clone();
}

std::unique_ptr<Conductor> makeConductor (DiffusionModel model, const std::string& id, const std::string& hash,
                                          MusicFeaturizer featurizer)
{
    watchForks();
    auto impl = std::make_unique<Conductor::Impl>();
    model->eval();
    impl->featurizer = featurizer ? featurizer : model->featurizer();
    impl->model = std::move (model);
    impl->id = id;
    impl->hash = hash;
    return std::make_unique<Conductor> (std::move (impl));
}

std::unique_ptr<Conductor> Conductor::load (const std::string& given)
{
    const auto path = given.empty() ? defaultModelPath() : given;
    if (path.empty())
        throw Error ("the bundled default model was not found (looked for " + defaultModelPlaces()
                     + "); give a model's path");
    std::error_code ec;
    if (! std::filesystem::is_regular_file (path, ec))
        throw Error (path, "model not found");
    watchForks(); // before the first model call
    auto loaded = [&]
    {
        const std::lock_guard<std::timed_mutex> lock (inferenceMutex());
        const Held held;
        return loadDiffusionModelWithId (path);
    }();
    return makeConductor (std::move (loaded.model), loaded.id, loaded.fileSha256);
}

Conductor::Conductor (std::unique_ptr<Impl> i) : impl (std::move (i)) {}

Conductor::~Conductor() = default;

std::string Conductor::modelId() const
{
    return impl->id;
}

std::string Conductor::modelHash() const
{
    return impl->hash;
}

ConductorInfo Conductor::info() const
{
    const auto& c = impl->model->config;
    return { impl->id,
             impl->hash,
             c.maxWindow(),
             c.guidanceTrained,
             c.beatPhase,
             c.distilled ? int (c.distilled->timesteps.size()) : 0,
             c.distilled ? c.distilled->guidance : 1.0f,
             c.distilled ? float (c.distilled->guidanceLow) : 0.0f,
             c.distilled ? float (c.distilled->guidanceHigh) : 1.0f,
             c.distilled ? c.distilled->alwaysGuided : std::vector<int>() };
}

int Conductor::motionFramesFor (int melFrames)
{
    return melFrames <= 0 ? 0 : (melFrames + 2) / 3;
}

float Conductor::guidanceFor (const Request& request) const
{
    return conductedGuidance (request, impl->model->config);
}

void Conductor::validate (const Request& request) const
{
    validateRequest (request, impl->model->config);
}

int Conductor::stepsFor (const Request& request) const
{
    return resolvedSteps (request, impl->model->config);
}

Result Conductor::generate (const Music& music, const Request& request, const GenerateProgress& progress,
                            const std::atomic<bool>* cancel)
{
    Result r;
    r.guidance = guidanceFor (request);
    r.steps = stepsFor (request);
    auto resolved = request;
    resolved.guidance = r.guidance;
    resolved.beats =
        beatsForExcerpt (request, music.start, music.mel.frames / double (layout::melFps), impl->model->config);
    r.raw = extend (Motion(), music.mel, resolved, progress, cancel, &r.beats);
    r.motion = presentMotion (r.raw, { request.smooth, request.holdLimbs });
    return r;
}

Result Conductor::generate (const std::string& audioPath, const Request& request, const GenerateProgress& progress,
                            const std::atomic<bool>* cancel)
{
    return generate (listen (audioPath, request), request, progress, cancel);
}

Result Conductor::generate (const std::vector<float>& samples, double sampleRate, const Request& request,
                            const GenerateProgress& progress, const std::atomic<bool>* cancel)
{
    return generate (listen (samples, sampleRate, request), request, progress, cancel);
}

Result Conductor::generate (const MelFrames& mel, const Request& request, const GenerateProgress& progress,
                            const std::atomic<bool>* cancel)
{
    check (request.start == 0.0 && request.duration == 0.0,
           "generate: a mel is conducted whole (the request's start and duration are for audio)");
    return generate (Music { mel, 0.0, mel.frames / double (layout::melFps) }, request, progress, cancel);
}

Motion Conductor::extend (const Motion& sofar, const MelFrames& melSoFar, const Request& request,
                          const GenerateProgress& progress, const std::atomic<bool>* cancel, BeatGrid* followed)
{
    std::unique_lock<std::timed_mutex> lock (inferenceMutex(), std::defer_lock);
    for (;;)
    {
        if (cancel != nullptr && cancel->load())
            return sofar; // cancelled while another instance's call ran: nothing new
        if (cancel != nullptr && forkWaiting) // a fork goes first: a cancellable call waits for it
            std::this_thread::sleep_for (std::chrono::milliseconds (10));
        else if (lock.try_lock_for (std::chrono::milliseconds (10)))
            break;
    }
    const Held held;
    std::atomic<bool> stop { false }; // the caller's cancel, or a fork waiting (a cancellable call steps aside)
    const GenerateProgress stepped = [&] (double p)
    {
        if (progress)
            progress (p);
        stop = cancel->load() || forkWaiting.load();
    };
    auto mel = fromMel (melSoFar);
    auto past = impl->model->normalizeMotion (fromMotion (sofar));
    const auto o = longFormOptions (request, impl->model->config);
    impl->model->denoiser->useBfloat16Stylization (request.bfloat16);
    impl->model->music_encoder->useChannelsLast (request.bfloat16); // the fast arithmetic, or the reference's
    auto xy = generateLongForm (
        impl->model->denoiser, impl->model->diffusion, impl->featurizer, mel, past, o,
        cancel != nullptr ? LongFormControl { stepped, &stop } : LongFormControl { progress, nullptr },
        impl->model->pieceFeatures (melSoFar, sofar.frames - o.window, request.beats, followed));
    auto out = toMotion (impl->model->denormalizeMotion (xy));
    std::copy (sofar.xy.begin(), sofar.xy.end(), out.xy.begin()); // the past exactly, not through a float round trip
    return out;
}

BeatGrid Conductor::followedBeats (const MelFrames& mel, const Request& request) const
{
    std::lock_guard<std::timed_mutex> lock (inferenceMutex());
    const Held held;
    if (! impl->model->config.beatPhase)
        return {};
    checkMel (mel);
    return impl->model->findBeats (mel.values.data(), mel.frames, request.beats);
}

} // namespace ictus
