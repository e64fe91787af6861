#include "EngineGenerator.h"

#include <stdexcept>

#if ICTUS_HAVE_ENGINE
 #include "ictus/ConductorSession.h"
#endif

namespace ictus
{

#if ICTUS_HAVE_ENGINE

/** The engine's streaming session on a loaded model, with the plugin's settings as its request. */
class EngineGenerator : public MotionGenerator
{
public:
    explicit EngineGenerator (const std::string& path)
        : conductor (Conductor::load (path)), session (*conductor), modelPath (path)
    {
    }

    ModelInfo info() const override
    {
        return { conductor->modelId(), conductor->modelHash(), modelPath, conductor->info().supportsGuidance, true };
    }

    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override
    {
        Request request;
        if (settings.steps > 0)
            request.steps = settings.steps;
        request.guidance = settings.guidance;
        request.seed = std::uint64_t (settings.seed);
        return session.extend (
            sofar, audio, targetFrames, request, settings.hostTempo,
            [&] (double p)
            {
                if (progress)
                    progress (float (p));
            },
            &cancel);
    }

    /** The beats the last extension followed, found in its own pass (no second run of the beat network). */
    BeatGrid followedBeats() const override { return session.followedBeats(); }

private:
    std::unique_ptr<Conductor> conductor;
    ConductorSession session;
    std::string modelPath;
};

GeneratorFactory defaultGeneratorFactory()
{
    return [] (const std::string& path) -> std::unique_ptr<MotionGenerator>
    { return std::make_unique<EngineGenerator> (path); };
}

#else

GeneratorFactory defaultGeneratorFactory()
{
    return [] (const std::string& path) -> std::unique_ptr<MotionGenerator>
    { throw std::runtime_error (path + ": this build of Ictus has no diffusion engine, so it cannot load models"); };
}

#endif

} // namespace ictus
