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
        followed = {};
        updateMel (std::int64_t (sofar.frames) * samplesPerMotionFrame, audio);
        finishWhenIdle();
        const int until = std::min (targetFrames, Conductor::motionFramesFor (mel.frames) - (finished ? 0 : lookaheadFrames));
        if (until <= sofar.frames)
            return sofar;
        const int melFrames = std::min (mel.frames, (until + lookaheadFrames) * layout::melPerMotion);
        MelFrames prefix; // a copy only when catching up in chunks; while playing the whole mel is the input
        if (melFrames < mel.frames)
            prefix = { melFrames, { mel.values.begin(), mel.values.begin() + std::ptrdiff_t (melFrames) * layout::melBins } };
        const auto& input = melFrames < mel.frames ? prefix : mel;
        GenerateOptions options;
        options.steps = settings.steps;
        options.guidance = conductor->info().supportsGuidance ? settings.guidance : 1.0f;
        options.seed = std::uint64_t (settings.seed);
        options.untilFrame = until;
        if (settings.hostTempo && audio.hostBeats && conductor->info().followsBeats)
            options.beats = hostBeatsOf (audio, input.frames);
        return conductor->extend (sofar, input, options, [&] (double p) { if (progress) progress (float (p)); }, &cancel, &followed);
    }

    /** The beats the last extension followed, found in its own pass (no second run of the beat network). */
    BeatGrid followedBeats() const override { return followed; }

private:
    using Clock = std::chrono::steady_clock;

    /** While audio keeps coming, the newest second of it is only context (its beats, the music features), not yet
        conducted. Extensions every second over 27 synthetic clips (the engine's path, guidance 2, 20 steps, shown):
        BC 0.716 / 0.653 with it, 0.697 / 0.642 without, one-shot generation 0.724 / 0.668; capture-to-motion
        latency (bench_plugin) 1.82 s mean against 0.88 s. When the host stops, the rest is made. */
    static constexpr int lookaheadFrames = layout::motionFps;

    /** The host's beats over the mel's span, when there are enough to follow (else the model finds its own). */
    static BeatGrid hostBeatsOf (const AudioSpan& audio, int melFrames)
    {
        auto grid = audio.hostBeats (0.0, double (melFrames) / layout::melFps);
        return grid.seconds.size() >= 2 ? grid : BeatGrid {};
    }

    /** Feeds the streaming mel the audio it has not had; starts it again when audio it had changed (told by the
        worker, or implied by motion cut back beyond the look-ahead) or when audio comes after it was finished. */
    void updateMel (std::int64_t unchangedSamples, const AudioSpan& audio)
    {
        const auto slack = std::int64_t (streaming.latencySamples()) + (3 + lookaheadFrames) * samplesPerMotionFrame;
        const bool changed = (audio.changedFrom >= 0 && audio.changedFrom < fed) || fed > unchangedSamples + slack;
        if (changed || (finished && audio.end > fed))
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
        the STFT's and the conducting's look-ahead, are made too; more audio later restarts the mel (cheap: 48 ms
        per minute of audio). */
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
    BeatGrid followed;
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
