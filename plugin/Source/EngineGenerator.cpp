#include "EngineGenerator.h"

#include <chrono>
#include <stdexcept>

#if ICTUS_HAVE_ENGINE
 #include "api/Conductor.h"
 #include "audio/StreamingMel.h"
#endif

namespace ictus
{

#if ICTUS_HAVE_ENGINE

/** A Conductor model fed by a streaming mel of the captured timeline; the mel is recomputed from the start
    only when audio it already used was re-captured. */
class EngineGenerator : public MotionGenerator
{
public:
    explicit EngineGenerator (const std::string& path) : conductor (Conductor::load (path)), modelPath (path) {}

    ModelInfo info() const override { return { conductor->modelId(), conductor->modelHash(), modelPath }; }

    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override
    {
        updateMel (std::int64_t (sofar.frames) * samplesPerMotionFrame, audio);
        if (mel.frames < targetFrames * layout::melPerMotion)
            finishWhenIdle();
        MelFrames prefix;
        prefix.frames = std::min (mel.frames, targetFrames * layout::melPerMotion);
        prefix.values.assign (mel.values.begin(), mel.values.begin() + std::ptrdiff_t (prefix.frames) * layout::melBins);
        if (Conductor::motionFramesFor (prefix.frames) <= sofar.frames)
            return sofar;
        GenerateOptions options;
        options.steps = settings.steps;
        options.guidance = conductor->info().supportsGuidance ? settings.guidance : 1.0f;
        options.seed = std::uint64_t (settings.seed);
        if (settings.hostTempo && audio.hostBeats && conductor->info().followsBeats)
            options.beats = hostBeatsOf (audio, prefix.frames);
        return conductor->extend (sofar, prefix, options, [&] (double p) { if (progress) progress (float (p)); }, &cancel);
    }

private:
    using Clock = std::chrono::steady_clock;

    /** The host's beats over the mel's span, when there are enough to follow (else the model finds its own). */
    static BeatGrid hostBeatsOf (const AudioSpan& audio, int melFrames)
    {
        auto grid = audio.hostBeats (0.0, double (melFrames) / layout::melFps);
        return grid.seconds.size() >= 2 ? grid : BeatGrid {};
    }

    void updateMel (std::int64_t unchangedSamples, const AudioSpan& audio)
    {
        const bool changed = fed > unchangedSamples + std::int64_t (streaming.latencySamples()) + 3 * samplesPerMotionFrame;
        if (changed || (finished && audio.end > fed)) // audio the mel used changed, or more came after the end: start again
            streaming.reset(), mel = {}, fed = 0, finished = false;
        const auto count = audio.end - fed;
        if (count <= 0)
            return;
        lastAudio = Clock::now();
        const auto samples = audio.read (fed, count);
        streaming.push (samples.data(), samples.size(), mel);
        fed += count;
    }

    /** When no audio came for a while (the host stopped), ends the stream so that the last frames, which wait for
        the STFT's look-ahead, are made too; more audio later restarts the mel (cheap: 48 ms per minute of audio). */
    void finishWhenIdle()
    {
        if (! finished && fed > 0 && Clock::now() - lastAudio > std::chrono::milliseconds (300))
            streaming.finish (mel), finished = true;
    }

    std::unique_ptr<Conductor> conductor;
    std::string modelPath;
    Clock::time_point lastAudio = Clock::now();
    bool finished = false;
    StreamingMel streaming;
    MelFrames mel;
    std::int64_t fed = 0;
};

GeneratorFactory defaultGeneratorFactory()
{
    return [] (const std::string& path) -> std::unique_ptr<MotionGenerator> { return std::make_unique<EngineGenerator> (path); };
}

#else

GeneratorFactory defaultGeneratorFactory()
{
    return [] (const std::string& path) -> std::unique_ptr<MotionGenerator>
    {
        throw std::runtime_error (path + ": this build of Ictus has no diffusion engine, so it cannot load models");
    };
}

#endif

} // namespace ictus
