// bench_plugin: what the plugin costs the host.
//   BM_ProcessBlock       : one processBlock of 512 stereo samples with a play head (target < 5 us).
//   BM_PaintFigure        : the conductor drawn into the editor's image (painter), per frame.
//   BM_EditorFrame        : the whole editor rendered (figure, beat strip, controls), per frame.
//   BM_CaptureToMotion/S  : S seconds of real-time play (10, 60: after a minute the beats are found in 36 s of
//                           music a call); seconds from each second's capture until the motion covers it, with the
//                           bundled default model (or ICTUS_BENCH_MODEL=a checkpoint; =procedural for the stand-in,
//                           which measures only the plumbing).

#include "EngineGenerator.h"
#include "PluginEditor.h"
#include "PluginProcessor.h"
#include "ProceduralGenerator.h"

#include <benchmark/benchmark.h>

#include <cmath>

using namespace ictus;

namespace
{
class PlayHead : public juce::AudioPlayHead
{
public:
    juce::Optional<PositionInfo> getPosition() const override { return info; }
    PositionInfo info;
};

std::unique_ptr<IctusProcessor> makeProcessor()
{
    return std::make_unique<IctusProcessor> (GeneratorFactory {}, std::make_unique<ProceduralGenerator>());
}

void fill (juce::AudioBuffer<float>& buffer, juce::int64 start, double rate)
{
    for (int c = 0; c < buffer.getNumChannels(); ++c)
        for (int i = 0; i < buffer.getNumSamples(); ++i)
            buffer.setSample (c, i, 0.3f * float (std::sin (2.0 * 3.14159265 * 440.0 * double (start + i) / rate)));
}
} // namespace

static void BM_ProcessBlock (benchmark::State& state)
{
    auto p = makeProcessor();
    p->writer().stop(); // drained between timed batches instead, so the timed path always finds room
    p->worker().stop();
    PlayHead head;
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (44100, 512);
    p->prepareToPlay (44100, 512);
    juce::AudioBuffer<float> buffer (2, 512);
    fill (buffer, 0, 44100);
    juce::MidiBuffer midi;
    juce::int64 position = 0, count = 0;
    for (auto _ : state)
    {
        head.info.setTimeInSamples (position);
        head.info.setIsPlaying (true);
        head.info.setBpm (120.0);
        head.info.setPpqPosition (double (position) / 44100.0 * 2.0);
        p->processBlock (buffer, midi);
        position += 512;
        if (++count % 1024 == 0)
        {
            state.PauseTiming();
            p->writer().drain();
            state.ResumeTiming();
        }
    }
    state.counters["dropped"] = double (p->droppedBlocks());
    p->setPlayHead (nullptr);
}
BENCHMARK (BM_ProcessBlock)->Unit (benchmark::kMicrosecond);

static ViewFrame someFrame()
{
    ViewFrame f;
    auto m = std::make_shared<Motion>();
    ProceduralGenerator g;
    std::atomic<bool> cancel { false };
    AudioSpan audio { 30 * 735,
                      [] (std::int64_t, std::int64_t n) { return std::vector<float> (size_t (n), 0.1f); },
                      {} };
    *m = g.extend ({}, audio, 60, {}, {}, cancel);
    f.motion = m;
    f.frame = 45.5;
    f.beatFlash = 0.5;
    f.elapsed = "0:01.5";
    return f;
}

static void BM_PaintFigure (benchmark::State& state)
{
    juce::Image image (juce::Image::ARGB, int (state.range (0)), int (state.range (1)), true,
                       juce::SoftwareImageType());
    const auto frame = someFrame();
    for (auto _ : state)
        ConductorView::renderFigure (image, frame);
}
BENCHMARK (BM_PaintFigure)->Args ({ 708, 450 })->Args ({ 1280, 720 })->Unit (benchmark::kMillisecond);

static void BM_EditorFrame (benchmark::State& state)
{
    auto p = makeProcessor();
    p->worker().setMotion (*someFrame().motion);
    IctusEditor editor (*p);
    juce::Image image (juce::Image::ARGB, editor.getWidth(), editor.getHeight(), true, juce::SoftwareImageType());
    for (auto _ : state)
    {
        editor.refresh();
        juce::Graphics g (image);
        editor.paintEntireComponent (g, true);
    }
    state.counters["width"] = editor.getWidth();
    state.counters["height"] = editor.getHeight();
}
BENCHMARK (BM_EditorFrame)->Unit (benchmark::kMillisecond);

static void BM_CaptureToMotion (benchmark::State& state)
{
    auto model = juce::SystemStats::getEnvironmentVariable ("ICTUS_BENCH_MODEL", ICTUS_BUNDLED_MODEL);
    if (model == "procedural" || ! juce::File (model).existsAsFile())
        model = {};
    std::unique_ptr<IctusProcessor> p;
    if (model.isNotEmpty())
    {
        p = std::make_unique<IctusProcessor> (defaultGeneratorFactory(), std::make_unique<ProceduralGenerator>());
        p->loadModel (model);
        for (int waited = 0; p->worker().model().path.empty() && waited < 30000; waited += 10)
            juce::Thread::sleep (10); // measured from a loaded model, as when the host plays
    }
    else
        p = makeProcessor();
    PlayHead head;
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (44100, 512);
    p->prepareToPlay (44100, 512);
    juce::AudioBuffer<float> buffer (2, 512);
    juce::MidiBuffer midi;
    const auto seconds = juce::int64 (state.range (0));
    double worst = 0.0, sum = 0.0;
    int measured = 0;
    for (auto _ : state)
    {
        // Play in real time; after each second, note how long until the motion covers it.
        const auto start = juce::Time::getMillisecondCounterHiRes();
        std::vector<double> capturedAt;
        juce::int64 position = 0;
        int nextSecond = 1;
        while (position < 44100 * seconds
               || (! capturedAt.empty() && p->worker().motion()->frames < 30 * seconds
                   && juce::Time::getMillisecondCounterHiRes() - start < 1000.0 * (seconds + 110)))
        {
            const double now = juce::Time::getMillisecondCounterHiRes();
            if (position < 44100 * seconds && now - start >= double (position) / 44.1)
            {
                fill (buffer, position, 44100);
                head.info.setTimeInSamples (position);
                head.info.setIsPlaying (true);
                p->processBlock (buffer, midi);
                position += 512;
                if (position >= juce::int64 (nextSecond) * 44100)
                    capturedAt.push_back (now), ++nextSecond;
            }
            const int frames = p->worker().motion()->frames;
            while (measured < int (capturedAt.size()) && frames >= (measured + 1) * 30)
            {
                const double delay = (now - capturedAt[size_t (measured)]) / 1000.0;
                worst = std::max (worst, delay), sum += delay, ++measured;
            }
            juce::Thread::sleep (1);
        }
    }
    state.counters["mean_s"] = measured > 0 ? sum / measured : -1.0;
    state.counters["worst_s"] = worst;
    state.counters["seconds_measured"] = measured;
    state.SetLabel (model.isNotEmpty() ? p->worker().model().id : "procedural stand-in");
    p->setPlayHead (nullptr);
}
BENCHMARK (BM_CaptureToMotion)->Arg (10)->Arg (60)->Iterations (1)->Unit (benchmark::kSecond);

int main (int argc, char** argv)
{
    juce::ScopedJuceInitialiser_GUI juce;
    benchmark::Initialize (&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
