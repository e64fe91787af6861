// bench_plugin: what the plugin costs the host.
//   BM_ProcessBlock       : one processBlock of 512 stereo samples with a play head (target < 5 us).
//   BM_PaintFigure        : the conductor drawn into the editor's image (painter), per frame.
//   BM_EditorFrame        : the whole editor rendered (figure, beat strip, controls), per frame.
//   BM_CaptureToMotion/S  : S seconds of real-time play (10, 60: after a minute the beats are found in 36 s of
//                           music a call); seconds from each second's capture until the motion covers it, with the
//                           bundled default model (or ICTUS_BENCH_MODEL=a checkpoint; =procedural for the stand-in,
//                           which measures only the plumbing).
//   BM_PlayDuringRefinement/S : S seconds played, the host stopped, play resumed while the streamed take is being
//                           refined: the capture to motion after the resumed play and the refinement's time.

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

namespace
{
/** The bundled default model (or ICTUS_BENCH_MODEL=a checkpoint; =procedural for the stand-in) in a processor. */
std::unique_ptr<IctusProcessor> benchProcessor (juce::String& model)
{
    model = juce::SystemStats::getEnvironmentVariable ("ICTUS_BENCH_MODEL", ICTUS_BUNDLED_MODEL);
    if (model == "procedural" || ! juce::File (model).existsAsFile())
        model = {};
    if (model.isEmpty())
        return makeProcessor();
    auto p = std::make_unique<IctusProcessor> (defaultGeneratorFactory(), std::make_unique<ProceduralGenerator>());
    p->loadModel (model);
    for (int waited = 0; p->worker().model().path.empty() && waited < 30000; waited += 10)
        juce::Thread::sleep (10); // measured from a loaded model, as when the host plays
    return p;
}

/** Seconds from each second's capture until the motion covers it. */
struct Latency
{
    double first = -1.0, worst = 0.0, sum = 0.0;
    int measured = 0;
};

/** Plays [from, from + seconds) s of a tone in real time, noting when the motion covers each second. */
Latency playInRealTime (IctusProcessor& p, PlayHead& head, int from, int seconds)
{
    juce::AudioBuffer<float> buffer (2, 512);
    juce::MidiBuffer midi;
    Latency l;
    const auto start = juce::Time::getMillisecondCounterHiRes();
    std::vector<double> capturedAt;
    const auto begin = juce::int64 (from) * 44100, end = juce::int64 (from + seconds) * 44100;
    juce::int64 position = begin;
    int nextSecond = from + 1;
    while (position < end
           || (! capturedAt.empty() && p.worker().motion()->frames < 30 * (from + seconds)
               && juce::Time::getMillisecondCounterHiRes() - start < 1000.0 * (seconds + 110)))
    {
        const double now = juce::Time::getMillisecondCounterHiRes();
        if (position < end && now - start >= double (position - begin) / 44.1)
        {
            fill (buffer, position, 44100);
            head.info.setTimeInSamples (position);
            head.info.setIsPlaying (true);
            p.processBlock (buffer, midi);
            position += 512;
            if (position >= juce::int64 (nextSecond) * 44100)
                capturedAt.push_back (now), ++nextSecond;
        }
        const int frames = p.worker().motion()->frames;
        while (l.measured < int (capturedAt.size()) && frames >= (from + l.measured + 1) * 30)
        {
            const double delay = (now - capturedAt[size_t (l.measured)]) / 1000.0;
            if (l.measured == 0)
                l.first = delay;
            l.worst = std::max (l.worst, delay), l.sum += delay, ++l.measured;
        }
        juce::Thread::sleep (1);
    }
    return l;
}

void prepare (IctusProcessor& p, PlayHead& head)
{
    p.setPlayHead (&head);
    p.setRateAndBufferSizeDetails (44100, 512);
    p.prepareToPlay (44100, 512);
}
} // namespace

static void BM_CaptureToMotion (benchmark::State& state)
{
    juce::String model;
    auto p = benchProcessor (model);
    PlayHead head;
    prepare (*p, head);
    Latency l;
    for (auto _ : state)
        l = playInRealTime (*p, head, 0, int (state.range (0)));
    state.counters["mean_s"] = l.measured > 0 ? l.sum / l.measured : -1.0;
    state.counters["worst_s"] = l.worst;
    state.counters["seconds_measured"] = l.measured;
    state.SetLabel (model.isNotEmpty() ? p->worker().model().id : "procedural stand-in");
    p->setPlayHead (nullptr);
}
BENCHMARK (BM_CaptureToMotion)->Arg (10)->Arg (60)->Iterations (1)->Unit (benchmark::kSecond);

/** S seconds played in real time, the host stopped; once the worker refines the streamed take, play resumes for
    10 s, then stops. resumed_first_s / resumed_mean_s: capture to motion after the resumed play (the refining
    extension in progress is cancelled when the audio arrives); streamed_mean_s: before the first stop; refine_s: from
   the second stop until the whole take (S + 10 s) is refined (the worker waits GenerationWorker::refineAfterSeconds
   first). */
static void BM_PlayDuringRefinement (benchmark::State& state)
{
    juce::String model;
    auto p = benchProcessor (model);
    PlayHead head;
    prepare (*p, head);
    const int seconds = int (state.range (0));
    Latency streamed, resumed;
    double refine = -1.0;
    for (auto _ : state)
    {
        streamed = playInRealTime (*p, head, 0, seconds);
        head.info.setIsPlaying (false);
        const double stopped = juce::Time::getMillisecondCounterHiRes();
        auto& worker = p->worker();
        while (worker.status().text.rfind ("Refining", 0) != 0 && worker.draftFrom() >= 0
               && juce::Time::getMillisecondCounterHiRes() - stopped < 30000.0)
            juce::Thread::sleep (1);
        resumed = playInRealTime (*p, head, seconds, 10);
        head.info.setIsPlaying (false);
        const double again = juce::Time::getMillisecondCounterHiRes();
        while (worker.draftFrom() >= 0 && juce::Time::getMillisecondCounterHiRes() - again < 120000.0)
            juce::Thread::sleep (5);
        refine = (juce::Time::getMillisecondCounterHiRes() - again) / 1000.0;
    }
    state.counters["streamed_mean_s"] = streamed.measured > 0 ? streamed.sum / streamed.measured : -1.0;
    state.counters["resumed_first_s"] = resumed.first;
    state.counters["resumed_mean_s"] = resumed.measured > 0 ? resumed.sum / resumed.measured : -1.0;
    state.counters["refine_s"] = refine;
    state.SetLabel (model.isNotEmpty() ? p->worker().model().id : "procedural stand-in");
    p->setPlayHead (nullptr);
}
BENCHMARK (BM_PlayDuringRefinement)->Arg (30)->Iterations (1)->Unit (benchmark::kSecond);

int main (int argc, char** argv)
{
    juce::ScopedJuceInitialiser_GUI juce;
    benchmark::Initialize (&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
