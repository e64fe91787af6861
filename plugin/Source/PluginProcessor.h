#pragma once

#include "CaptureCache.h"
#include "CaptureFifo.h"
#include "CaptureTimeline.h"
#include "CaptureWriter.h"
#include "ExportJob.h"
#include "GenerationWorker.h"
#include "StandalonePlayer.h"

#include <juce_audio_processors/juce_audio_processors.h>

namespace ictus
{

/** The host transport as the editor sees it: written by the audio thread with atomics, read anywhere. */
struct TransportView
{
    double seconds = -1.0; ///< host position of the last block's start, negative when the host gave none
    bool playing = false;
    double bpm = 0.0; ///< 0 when unknown
    double ppq = 0.0;
    bool hasPpq = false;
    int numerator = 4;
    double stampMs = 0.0; ///< Time::getMillisecondCounterHiRes() when the block arrived
};

/** The Ictus audio processor: passes audio through untouched, captures it with the host position into a
    lock-free FIFO, and owns the capture writer and the generation worker. */
class IctusProcessor : public juce::AudioProcessor
{
public:
    /** The plugin as hosts create it: the engine's model loader, the bundled model when present. */
    IctusProcessor();

    /** A processor with a given model loader and initial generator (tests). */
    IctusProcessor (GeneratorFactory factory, std::unique_ptr<MotionGenerator> initial);

    /** Stops the threads (cancelling generation) and saves the audio cache. */
    ~IctusProcessor() override;

    void prepareToPlay (double sampleRate, int maximumExpectedSamplesPerBlock) override;
    void releaseResources() override {}
    bool isBusesLayoutSupported (const BusesLayout& layouts) const override;
    void processBlock (juce::AudioBuffer<float>& buffer, juce::MidiBuffer& midi) noexcept override;

    juce::AudioProcessorEditor* createEditor() override;
    bool hasEditor() const override { return true; }
    const juce::String getName() const override { return "Ictus"; }
    bool acceptsMidi() const override { return false; }
    bool producesMidi() const override { return false; }
    bool isMidiEffect() const override { return false; }
    double getTailLengthSeconds() const override { return 0.0; }
    int getNumPrograms() override { return 1; }
    int getCurrentProgram() override { return 0; }
    void setCurrentProgram (int) override {}
    const juce::String getProgramName (int) override { return "Default"; }
    void changeProgramName (int, const juce::String&) override {}
    void getStateInformation (juce::MemoryBlock& destData) override;
    void setStateInformation (const void* data, int sizeInBytes) override;

    /** The automatable parameters: steps, guidance, seed, smoothing, host tempo, refine when stopped. */
    juce::AudioProcessorValueTreeState& parameters() { return params; }

    /** The settings the parameters hold now. */
    GenerationSettings settings() const;

    /** The background generation. */
    GenerationWorker& worker() { return generation; }

    /** The motion as the editor shows it and the exports write it: smoothed and limbs held while the smoothing
        parameter is on, else the worker's motion as generated. */
    std::shared_ptr<const Motion> shownMotion() const
    {
        return settings().smoothing ? generation.presentedMotion() : generation.motion();
    }

    /** The captured audio. */
    CaptureTimeline& timeline() { return captured; }

    /** The background writer (tests drain it directly). */
    CaptureWriter& writer() { return captureWriter; }

    /** The Standalone's file player. */
    StandalonePlayer& player() { return filePlayer; }

    /** The export running in the background (or the last one's result). */
    ExportJob& exporter() { return exportJob; }

    /** Starts exporting the motion so far to a .glb/.gltf or .mp4 (with the captured audio) in the background. */
    bool startExport (const juce::File& target, bool video);

    /** Standalone: decodes an audio file in the background for the player; the result goes to the status. */
    void openAudioFile (const juce::File& file);

    /** The transport of the last block. */
    TransportView transport() const;

    /** Loads another model on the worker (the current one stays if it fails). */
    void loadModel (const juce::String& path) { generation.requestModel (path.toStdString()); }

    /** Blocks dropped because the FIFO was full in realtime mode. */
    std::int64_t droppedBlocks() const { return dropped.load(); }

    /** The message from the last state restore ("" when it went well). */
    juce::String stateMessage() const;

    /** The remembered editor size (0 x 0 before the first resize). */
    juce::Rectangle<int> editorSize() const { return { editorWidth.load(), editorHeight.load() }; }

    /** Remembers the editor's size. */
    void setEditorSize (int w, int h) { editorWidth = w, editorHeight = h; }

    /** The file this instance keeps its captured audio in (in CaptureCache::folder() as it was at construction). */
    juce::File cacheFile() const;

    /** The folder of capture caches: CaptureCache::folder() ($ICTUS_CACHE_DIR, else $XDG_CACHE_HOME/ictus or
     * ~/.cache/ictus). */
    static juce::File cacheFolder() { return CaptureCache::folder(); }

    /** Whether this instance holds the lease that keeps its cache from being evicted. */
    bool holdsCacheLease() const { return cacheLease.isHeld(); }

    /** The bundled default model: $ICTUS_DEFAULT_MODEL, the .vst3 bundle's Resources or beside the Standalone. */
    static juce::File defaultModelFile();

private:
    void capture (const juce::AudioBuffer<float>& buffer, const HostPosition& position, int numChannels) noexcept;
    bool waitForSpace (int numSamples) noexcept;
    void publishTransport (const HostPosition& position) noexcept;
    void resetToDefaults (const juce::String& message);
    void applyState (struct PluginState& state);
    void openCache (const juce::File& file, bool load);
    void loadCache (const juce::File& file);

    juce::AudioProcessorValueTreeState params;
    CaptureFifo fifo;
    CaptureTimeline captured;
    CaptureCache::Lease cacheLease; // given back after the writer's last save
    CaptureWriter captureWriter { fifo, captured };
    GenerationWorker generation;
    StandalonePlayer filePlayer;
    ExportJob exportJob;
    juce::ThreadPool background { 1 };
    std::atomic<std::int64_t> dropped { 0 };
    std::atomic<double> hostSeconds { -1.0 }, hostBpm { 0.0 }, hostPpq { 0.0 }, hostStampMs { 0.0 };
    std::atomic<bool> hostPlaying { false }, hostHasPpq { false };
    std::atomic<int> hostNumerator { 4 }, editorWidth { 0 }, editorHeight { 0 };
    juce::String instanceId, lastStateMessage, cacheNotice;
    juce::File cacheDir; // the cache folder when the processor was made
    std::int64_t cacheLimit = CaptureCache::defaultLimitBytes;
    mutable std::mutex messageLock;

    JUCE_DECLARE_NON_COPYABLE_WITH_LEAK_DETECTOR (IctusProcessor)
};

} // namespace ictus
