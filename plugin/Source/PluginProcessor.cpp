#include "PluginProcessor.h"

#include "CaptureCache.h"
#include "EngineGenerator.h"
#include "PluginEditor.h"
#include "PluginState.h"
#include "ProceduralGenerator.h"

namespace ictus
{

static juce::AudioProcessorValueTreeState::ParameterLayout createLayout()
{
    using namespace juce;
    AudioProcessorValueTreeState::ParameterLayout layout;
    // 0, the default, is the model's own: 50, or the schedule a distilled model was trained for
    layout.add (std::make_unique<AudioParameterInt> (
        ParameterID { "steps", 1 }, "Steps", 0, 1000, 0, AudioParameterIntAttributes().withStringFromValueFunction (
                                                             [] (int v, int) { return v == 0 ? String ("Auto") : String (v); })));
    layout.add (std::make_unique<AudioParameterFloat> (
        ParameterID { "guidance", 1 }, "Guidance", NormalisableRange<float> (0.0f, 10.0f, 0.1f), suggestedGuidance));
    layout.add (std::make_unique<AudioParameterInt> (ParameterID { "seed", 1 }, "Seed", 0, 9999, 0));
    layout.add (std::make_unique<AudioParameterBool> (ParameterID { "smoothing", 1 }, "Smoothing", true));
    layout.add (std::make_unique<AudioParameterBool> (ParameterID { "hostTempo", 1 }, "Host tempo", false));
    layout.add (std::make_unique<AudioParameterBool> (ParameterID { "refine", 1 }, "Refine when stopped", true));
    return layout;
}

IctusProcessor::IctusProcessor() : IctusProcessor (defaultGeneratorFactory(), std::make_unique<ProceduralGenerator>())
{
    const auto model = defaultModelFile();
    if (model.existsAsFile())
        generation.requestModel (model.getFullPathName().toStdString());
}

IctusProcessor::IctusProcessor (GeneratorFactory factory, std::unique_ptr<MotionGenerator> initial)
    : juce::AudioProcessor (BusesProperties()
                                .withInput ("Input", juce::AudioChannelSet::stereo(), true)
                                .withOutput ("Output", juce::AudioChannelSet::stereo(), true)),
      params (*this, nullptr, "Parameters", createLayout()),
      generation (captured, std::move (factory), std::move (initial)), instanceId (juce::Uuid().toString()),
      cacheDir (CaptureCache::folder())
{
    cacheLimit = CaptureCache::limitFromEnvironment (cacheNotice);
    openCache (cacheFile(), false);
    generation.setSettingsSource ([this] { return settings(); });
    captureWriter.start();
    generation.start();
}

IctusProcessor::~IctusProcessor()
{
    background.removeAllJobs (true, 30000);
    exportJob.cancelAndWait();
    generation.stop();
    captureWriter.stop();
}

GenerationSettings IctusProcessor::settings() const
{
    GenerationSettings s;
    s.steps = juce::roundToInt (params.getRawParameterValue ("steps")->load());
    s.guidance = params.getRawParameterValue ("guidance")->load();
    s.seed = juce::roundToInt (params.getRawParameterValue ("seed")->load());
    s.smoothing = params.getRawParameterValue ("smoothing")->load() > 0.5f;
    s.hostTempo = params.getRawParameterValue ("hostTempo")->load() > 0.5f;
    s.refine = params.getRawParameterValue ("refine")->load() > 0.5f;
    return s;
}

void IctusProcessor::prepareToPlay (double, int)
{
    // Nothing to allocate: the FIFO is sized for the largest rate and block at construction.
}

bool IctusProcessor::isBusesLayoutSupported (const BusesLayout& layouts) const
{
    const auto out = layouts.getMainOutputChannelSet();
    if (out != juce::AudioChannelSet::mono() && out != juce::AudioChannelSet::stereo())
        return false;
    return layouts.getMainInputChannelSet() == out;
}

void IctusProcessor::processBlock (juce::AudioBuffer<float>& buffer, juce::MidiBuffer&) noexcept
{
    juce::ScopedNoDenormals noDenormals;
    const int numIn = juce::jmin (getTotalNumInputChannels(), buffer.getNumChannels());
    for (int c = numIn; c < buffer.getNumChannels(); ++c)
        buffer.clear (c, 0, buffer.getNumSamples());
    HostPosition position = HostPosition::read (getPlayHead(), getSampleRate());
    if (filePlayer.render (buffer, position))
        position.sampleRate = getSampleRate() > 0.0 ? getSampleRate() : position.sampleRate;
    publishTransport (position);
    if (position.sampleRate > 0.0)
        capture (buffer, position, juce::jmax (numIn, filePlayer.isPlaying() ? buffer.getNumChannels() : numIn));
}

void IctusProcessor::publishTransport (const HostPosition& p) noexcept
{
    hostSeconds.store (p.hasTime || (p.hasPpq && p.hasBpm) ? p.seconds() : -1.0);
    hostPlaying.store (p.playing);
    hostBpm.store (p.hasBpm ? p.bpm : 0.0);
    hostPpq.store (p.ppq);
    hostHasPpq.store (p.hasPpq);
    hostNumerator.store (p.timeSigNumerator);
    hostStampMs.store (juce::Time::getMillisecondCounterHiRes());
}

TransportView IctusProcessor::transport() const
{
    return { hostSeconds.load(), hostPlaying.load(),   hostBpm.load(),    hostPpq.load(),
             hostHasPpq.load(),  hostNumerator.load(), hostStampMs.load() };
}

static HostPosition advanced (HostPosition p, int offset) noexcept
{
    if (offset == 0 || p.sampleRate <= 0.0)
        return p;
    const double seconds = offset / p.sampleRate;
    p.timeInSamples += offset;
    if (p.hasPpq && p.hasBpm)
        p.ppq += seconds * p.bpm / 60.0;
    return p;
}

bool IctusProcessor::waitForSpace (int numSamples) noexcept
{
    // Offline rendering only: the host waits for us, so waiting here loses nothing (about 20 s at most).
    for (int i = 0; i < 20000 && ! fifo.hasSpaceFor (numSamples); ++i)
    {
        captureWriter.wake();
        juce::Thread::sleep (1);
    }
    return fifo.hasSpaceFor (numSamples);
}

void IctusProcessor::capture (const juce::AudioBuffer<float>& buffer, const HostPosition& position,
                              int numChannels) noexcept
{
    const bool offline = isNonRealtime();
    const int n = buffer.getNumSamples();
    const int channels = juce::jlimit (0, 8, numChannels);
    for (int offset = 0; offset < n; offset += CaptureFifo::maxBlockSamples)
    {
        const int length = juce::jmin (CaptureFifo::maxBlockSamples, n - offset);
        const float* pointers[8] = {};
        for (int c = 0; c < channels; ++c)
            pointers[c] = buffer.getReadPointer (c) + offset;
        const auto p = advanced (position, offset);
        if (fifo.push (p, pointers, channels, length, offline))
            continue;
        if (! offline || ! waitForSpace (length) || ! fifo.push (p, pointers, channels, length, offline))
            dropped.fetch_add (1);
    }
}

bool IctusProcessor::startExport (const juce::File& target, bool video)
{
    ExportJob::Request r;
    r.kind = video ? ExportJob::Kind::mp4 : ExportJob::Kind::gltf;
    r.target = target;
    r.modelId = generation.model().id;
    const auto take = [this, video] (ExportJob::Request& q)
    {
        const auto [motion, beats] = generation.motionAndBeats (settings().smoothing); // one moment's pair
        q.motion = *motion;
        q.beatTimes = beats->seconds; // the video flashes on them, as the CLI's; the glTF lists them
        if (video)
            q.audio = captured.copy (0, std::int64_t (q.motion.frames) * samplesPerMotionFrame);
    };
    const auto refining = [this] { return generation.refinementComing(); };
    if (refining()) // the take is replaced in a moment (being refined, or the host just stopped): export that one
        r.waitWhile = refining, r.waitingFor = "the refinement", r.fill = take;
    else
        take (r); // what is shown now
    return exportJob.start (std::move (r));
}

void IctusProcessor::openAudioFile (const juce::File& file)
{
    background.addJob (
        [this, file]
        {
            const auto error = filePlayer.load (file, getSampleRate());
            std::lock_guard<std::mutex> guard (messageLock);
            lastStateMessage = error.isEmpty() ? "Opened " + file.getFileName() : error;
        });
}

juce::AudioProcessorEditor* IctusProcessor::createEditor()
{
    return new IctusEditor (*this);
}

juce::File IctusProcessor::cacheFile() const
{
    std::lock_guard<std::mutex> guard (messageLock);
    return CaptureCache::fileFor (cacheDir, instanceId);
}

void IctusProcessor::openCache (const juce::File& file, bool load)
{
    if (file != cacheLease.file())
        cacheLease = CaptureCache::Lease (file); // held before the file is read, so that no eviction removes it
    if (load && file.existsAsFile())
        loadCache (file);
    captureWriter.setCache (file, cacheLimit); // evicts the folder to the limit on the writer's thread
}

juce::File IctusProcessor::defaultModelFile()
{
#if ICTUS_HAVE_ENGINE
    const auto path = defaultModelPath(); // the engine's lookup: a .vst3's Contents/Resources, beside the Standalone
    return path.empty() ? juce::File() : juce::File (path);
#else
    return {};
#endif
}

juce::String IctusProcessor::stateMessage() const
{
    std::lock_guard<std::mutex> guard (messageLock);
    return lastStateMessage.isNotEmpty() ? lastStateMessage : cacheNotice;
}

void IctusProcessor::getStateInformation (juce::MemoryBlock& destData)
{
    PluginState s;
    s.parameters = params.copyState();
    s.editorWidth = editorWidth.load();
    s.editorHeight = editorHeight.load();
    const auto model = generation.model();
    s.modelId = model.id;
    s.modelHash = model.hash;
    s.modelPath = model.path;
    {
        std::lock_guard<std::mutex> guard (messageLock);
        s.instanceId = instanceId;
    }
    const auto [motion, beats] = generation.motionAndBeats();
    s.motion = *motion;
    s.beats = *beats; // so that a reopened project shows and exports the beats its motion follows
    destData = s.write();
}

void IctusProcessor::resetToDefaults (const juce::String& message)
{
    for (auto* p : getParameters())
        p->setValueNotifyingHost (p->getDefaultValue());
    generation.setMotion ({});
    std::lock_guard<std::mutex> guard (messageLock);
    lastStateMessage = message;
}

void IctusProcessor::applyState (PluginState& s)
{
    if (s.parameters.hasType (params.state.getType()))
        params.replaceState (s.parameters);
    editorWidth = s.editorWidth;
    editorHeight = s.editorHeight;
    {
        std::lock_guard<std::mutex> guard (messageLock);
        if (s.instanceId.isNotEmpty())
            instanceId = s.instanceId;
        lastStateMessage = {};
    }
    generation.setSettings (settings());
    generation.setMotion (std::move (s.motion), std::move (s.beats));
    openCache (cacheFile(), captured.end() == 0);
    if (s.modelPath.isNotEmpty() && s.modelPath.toStdString() != generation.model().path)
        generation.requestModel (s.modelPath.toStdString());
}

void IctusProcessor::loadCache (const juce::File& file)
{
    if (captured.load (file))
        return CaptureCache::touch (file); // used now: the least recently used caches are evicted first
    std::lock_guard<std::mutex> guard (messageLock);
    lastStateMessage =
        "The captured audio in " + file.getFullPathName() + " could not be read: play it again to capture it";
}

void IctusProcessor::setStateInformation (const void* data, int sizeInBytes)
{
    PluginState s;
    juce::String error;
    if (sizeInBytes < 0 || ! PluginState::read (data, size_t (juce::jmax (0, sizeInBytes)), s, error))
        return resetToDefaults (error);
    applyState (s);
}

} // namespace ictus

/** The entry point JUCE's plugin wrappers call. */
juce::AudioProcessor* JUCE_CALLTYPE createPluginFilter()
{
    return new ictus::IctusProcessor();
}
