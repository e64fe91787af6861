#pragma once

#include "PluginProcessor.h"
#include "ProceduralGenerator.h"
#include "TestSupport.h"

#include <juce_audio_formats/juce_audio_formats.h>
#include <juce_audio_processors/juce_audio_processors.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace ictus::test
{

/** Sets an environment variable for a scope, then puts back what it was (or unsets it): a test that needs its own
    cache folder leaves the one ctest gave the program (ICTUS_CACHE_DIR under the build tree) to the tests after it. */
class ScopedEnvironment
{
public:
    ScopedEnvironment (const char* variable, const juce::String& value) : name (variable)
    {
        if (const char* old = std::getenv (variable))
            had = true, was = old;
        setenv (variable, value.toRawUTF8(), 1);
    }
    ~ScopedEnvironment()
    {
        if (had)
            setenv (name.c_str(), was.c_str(), 1);
        else
            unsetenv (name.c_str());
    }

private:
    std::string name, was;
    bool had = false;
};

/** A play head the test moves by hand; every field can be left out. */
class FakePlayHead : public juce::AudioPlayHead
{
public:
    juce::Optional<PositionInfo> getPosition() const override
    {
        return present ? juce::Optional<PositionInfo> (info) : juce::nullopt;
    }

    PositionInfo info;
    bool present = true;

    /** A playing transport at a time in samples, 120 bpm 4/4. */
    void playAt (juce::int64 samples, double rate)
    {
        info = {};
        info.setTimeInSamples (samples);
        info.setIsPlaying (true);
        info.setBpm (120.0);
        info.setPpqPosition (double (samples) / rate * 2.0);
        info.setTimeSignature (juce::AudioPlayHead::TimeSignature { 4, 4 });
    }
};

/** A test signal: a sine whose frequency identifies the take, at an absolute time in seconds. */
inline float tone (double seconds, double frequency)
{
    return 0.5f * float (std::sin (2.0 * juce::MathConstants<double>::pi * frequency * seconds));
}

/** Plays `seconds` of a tone through the processor from host sample `startSample`, in blocks; the play head
    (may be null) follows along; returns false if any output sample differed from its input. */
inline bool play (IctusProcessor& p, FakePlayHead* head, double rate, int block, juce::int64 startSample,
                  double seconds, double frequency, int channels = 2, const std::function<void()>& everyBlock = {})
{
    juce::AudioBuffer<float> buffer (channels, block);
    juce::MidiBuffer midi;
    bool unchanged = true;
    const auto total = juce::int64 (seconds * rate);
    for (juce::int64 done = 0; done < total; done += block)
    {
        const int n = int (juce::jmin<juce::int64> (block, total - done));
        buffer.setSize (channels, n, false, false, true);
        for (int c = 0; c < channels; ++c)
            for (int i = 0; i < n; ++i)
                buffer.setSample (c, i,
                                  tone (double (startSample + done + i) / rate, frequency) * (c == 0 ? 1.0f : 0.9f));
        if (head != nullptr)
            head->playAt (startSample + done, rate);
        p.processBlock (buffer, midi);
        for (int c = 0; c < channels && unchanged; ++c)
            for (int i = 0; i < n && unchanged; ++i)
                unchanged = buffer.getSample (c, i)
                            == tone (double (startSample + done + i) / rate, frequency) * (c == 0 ? 1.0f : 0.9f);
        if (everyBlock)
            everyBlock();
    }
    return unchanged;
}

/** Waits (polling) until the condition holds or the timeout passes; returns the condition. */
inline bool waitFor (const std::function<bool()>& condition, int timeoutMs = 20000)
{
    const auto end = juce::Time::getMillisecondCounter() + juce::uint32 (timeoutMs);
    while (! condition())
    {
        if (juce::Time::getMillisecondCounter() > end)
            return false;
        juce::Thread::sleep (10);
    }
    return true;
}

/** Writes `seconds` of a 440 Hz tone as a 44.1 kHz stereo WAV file. */
inline void writeTestWav (const juce::File& file, double seconds)
{
    juce::AudioBuffer<float> audio (2, int (seconds * 44100));
    for (int i = 0; i < audio.getNumSamples(); ++i)
        audio.setSample (0, i, tone (i / 44100.0, 440.0)), audio.setSample (1, i, tone (i / 44100.0, 440.0));
    file.deleteFile();
    std::unique_ptr<juce::AudioFormatWriter> writer (
        juce::WavAudioFormat().createWriterFor (new juce::FileOutputStream (file), 44100.0, 2, 16, {}, 0));
    writer->writeFromAudioSampleBuffer (audio, 0, audio.getNumSamples());
}

/** Sets a parameter to a plain value as a host would. */
inline void setParameter (IctusProcessor& p, const char* id, float plainValue)
{
    auto* parameter = p.parameters().getParameter (id);
    parameter->setValueNotifyingHost (parameter->convertTo0to1 (plainValue));
}

/** The procedural stand-in under a checkpoint's name, reading Guidance or not (ModelInfo::usesGuidance). */
class NamedGenerator : public ProceduralGenerator
{
public:
    explicit NamedGenerator (bool readsGuidance = false) : guided (readsGuidance) {}
    ModelInfo info() const override
    {
        return { guided ? "diffusion-conductor:guided.ictus" : "diffusion-conductor:test.ictus", "abc",
                 guided ? "/models/guided.ictus" : "/models/test.ictus", guided };
    }

private:
    bool guided;
};

/** A loader of NamedGenerators: guided.ictus reads Guidance, any other .ictus does not, anything else is refused. */
inline GeneratorFactory namedGenerators()
{
    return [] (const std::string& path) -> std::unique_ptr<MotionGenerator>
    {
        if (! juce::File (path).hasFileExtension ("ictus"))
            throw std::runtime_error ("not a checkpoint");
        return std::make_unique<NamedGenerator> (juce::File (path).getFileName() == "guided.ictus");
    };
}

/** A procedural generator that says, after each call, that it followed a beat every half second over the whole
    timeline (past its frames too), in 3/4, each call's grid moved by 0.01 s times its number so that a beat shows
    which call it came from. Notes every call's new frames and grid. */
class BeatReportingGenerator : public ProceduralGenerator
{
public:
    struct Call
    {
        int first = 0, end = 0;
        BeatGrid grid;
        bool again = false;        ///< the span said the frames are conducted again over heard audio
        std::int64_t audioEnd = 0; ///< the span's end
    };

    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override
    {
        auto m = ProceduralGenerator::extend (sofar, audio, targetFrames, settings, progress, cancel);
        std::lock_guard<std::mutex> guard (lock);
        const double shift = 0.01 * double (calls.size() % 40);
        Call call { sofar.frames, m.frames, {}, audio.reconducting, audio.end };
        for (int k = 0; k < 200; ++k)
        {
            call.grid.seconds.push_back (shift + 0.5 * k);
            call.grid.indexInBar.push_back (k % 3);
            call.grid.beatsPerBar.push_back (3);
        }
        grid = call.grid;
        calls.push_back (std::move (call));
        return m;
    }

    BeatGrid followedBeats() const override
    {
        std::lock_guard<std::mutex> guard (lock);
        return grid;
    }

    /** The calls so far. */
    std::vector<Call> made() const
    {
        std::lock_guard<std::mutex> guard (lock);
        return calls;
    }

    /** The beats the motion follows after these calls: each call's beats over the frames it made, those of the
        calls before it kept before its first frame. */
    static BeatGrid expected (const std::vector<Call>& calls)
    {
        BeatGrid out;
        for (const auto& c : calls)
        {
            const double from = c.first / 30.0, to = c.end / 30.0;
            while (! out.seconds.empty() && out.seconds.back() >= from)
                out.seconds.pop_back(), out.indexInBar.pop_back(), out.beatsPerBar.pop_back();
            for (std::size_t i = 0; i < c.grid.seconds.size(); ++i)
                if (c.grid.seconds[i] >= from && c.grid.seconds[i] < to)
                {
                    out.seconds.push_back (c.grid.seconds[i]);
                    out.indexInBar.push_back (c.grid.indexInBar[i]);
                    out.beatsPerBar.push_back (c.grid.beatsPerBar[i]);
                }
        }
        return out;
    }

private:
    mutable std::mutex lock;
    std::vector<Call> calls;
    BeatGrid grid;
};

/** A processor with the procedural generator and a loader that refuses everything. */
inline std::unique_ptr<IctusProcessor> makeProcessor (GeneratorFactory factory = {})
{
    if (! factory)
        factory = [] (const std::string& path) -> std::unique_ptr<MotionGenerator>
        { throw std::runtime_error (path + ": not a model (test loader)"); };
    return std::make_unique<IctusProcessor> (std::move (factory), std::make_unique<ProceduralGenerator>());
}

/** A test processor at 44.1 kHz / 512 driven by the play head, with `seconds` of a 440 Hz tone played through it. */
inline std::unique_ptr<IctusProcessor> playedProcessor (FakePlayHead& head, double seconds)
{
    auto p = makeProcessor();
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (44100, 512);
    p->prepareToPlay (44100, 512);
    play (*p, &head, 44100, 512, 0, seconds, 440.0);
    return p;
}

} // namespace ictus::test
