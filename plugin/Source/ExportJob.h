#pragma once

#include "ictus/Types.h"

#include <juce_core/juce_core.h>

#include <atomic>
#include <functional>
#include <mutex>

namespace ictus
{

/** One export (glTF or MP4) running on its own background thread, with progress and cancel. */
class ExportJob : private juce::Thread
{
public:
    enum class Kind
    {
        gltf,
        mp4
    };

    /** What an export needs: the motion (as shown, written unchanged), the captured audio (mono 22.05 kHz) and names
     * for the metadata. */
    struct Request
    {
        Kind kind = Kind::gltf;
        juce::File target;
        Motion motion;
        std::vector<float> audio;
        std::string modelId;
        std::vector<double> beatTimes;
        /** When set, the export first waits (cancellable) while this says so, saying what for, then takes the
            motion, audio and beats with fill (an export asked for while the take is refined writes the refined take).
         */
        std::function<bool()> waitWhile;
        juce::String waitingFor;
        std::function<void (Request&)> fill;
    };

    ExportJob() : juce::Thread ("Ictus export") {}

    /** Cancels a running export and waits for it. */
    ~ExportJob() override { cancelAndWait(); }

    /** Starts an export; false when one is already running. */
    bool start (Request request);

    /** Asks the running export to stop (it deletes its partial file). */
    void cancel() { cancelled = true; }

    /** Cancels and joins. */
    void cancelAndWait();

    /** Whether an export runs now. */
    bool running() const { return isThreadRunning(); }

    /** The fraction done, 0..1. */
    double progress() const { return fraction.load(); }

    /** The motion the last export wrote or is writing (read it once running() is false; tests). */
    const Motion& writtenMotion() const { return job.motion; }

    /** The last result: "Exported <file>", "Export cancelled", or the error. */
    juce::String message() const;

    /** Whether this build has the exporters. */
    static bool available();

    /** Writes the beats now, as `ictus beats` does: stem.beats.txt, stem.labels.txt (Audacity) and stem.tempo.mid,
        the stem being the target less any of those endings (or .txt, .mid); returns the status line's message
        ("Exported beats to ..." or why not). Never throws. */
    static juce::String exportBeats (const juce::File& target, const BeatGrid& beats);

private:
    void run() override;
    bool waitAsAsked();
    void setMessage (const juce::String& m);

    Request job;
    std::atomic<bool> cancelled { false };
    std::atomic<double> fraction { 0.0 };
    mutable std::mutex lock;
    juce::String lastMessage;
};

} // namespace ictus
