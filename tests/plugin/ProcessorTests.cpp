// The processor driven directly with a fake play head: pass-through, no allocation, capture by timeline position
// (replays, loops, jumps, free running), rate and block changes, offline rendering that never drops.

#include "AllocationCounter.h"
#include "PluginTestSupport.h"

#include <gtest/gtest.h>

using namespace ictus;
using namespace ictus::test;

namespace
{
/** JUCE's message manager for the whole executable (parameters and editors need it). */
class JuceEnvironment : public ::testing::Environment
{
public:
    void SetUp() override { juce = std::make_unique<juce::ScopedJuceInitialiser_GUI>(); }
    void TearDown() override { juce.reset(); }
    std::unique_ptr<juce::ScopedJuceInitialiser_GUI> juce;
};
const auto* environment = ::testing::AddGlobalTestEnvironment (new JuceEnvironment);

/** The RMS difference between the timeline and a tone over [from, to) seconds. */
double toneError (const CaptureTimeline& t, double from, double to, double frequency)
{
    const auto a = juce::int64 (from * CaptureTimeline::rate), b = juce::int64 (to * CaptureTimeline::rate);
    const auto audio = t.copy (a, b - a);
    double sum = 0.0;
    for (size_t i = 0; i < audio.size(); ++i)
    {
        // The capture is the mono mix of L (gain 1) and R (gain 0.9).
        const double expected = 0.95 * tone (double (a + juce::int64 (i)) / CaptureTimeline::rate, frequency);
        sum += (audio[i] - expected) * (audio[i] - expected);
    }
    return std::sqrt (sum / double (juce::jmax<size_t> (1, audio.size())));
}

void prepare (IctusProcessor& p, double rate, int block, bool offline = false)
{
    p.setRateAndBufferSizeDetails (rate, block);
    p.setNonRealtime (offline);
    p.prepareToPlay (rate, block);
}
/** A processor at 44.1 kHz with the play head, its worker stopped: the test reads the timeline's changes itself. */
std::unique_ptr<IctusProcessor> capturingOnly (FakePlayHead& head, int block)
{
    auto p = makeProcessor();
    p->worker().stop();
    p->setPlayHead (&head);
    prepare (*p, 44100, block);
    return p;
}
} // namespace

TEST (Processor, PassesStereoAndMonoAudioThroughUnchangedWithZeroLatency)
{
    auto p = makeProcessor();
    EXPECT_EQ (p->getLatencySamples(), 0);
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 48000, 512);
    EXPECT_TRUE (play (*p, &head, 48000, 512, 0, 0.5, 440.0, 2));
    auto layout = p->getBusesLayout();
    layout.inputBuses.getReference (0) = juce::AudioChannelSet::mono();
    layout.outputBuses.getReference (0) = juce::AudioChannelSet::mono();
    ASSERT_TRUE (p->setBusesLayout (layout));
    prepare (*p, 48000, 512);
    EXPECT_TRUE (play (*p, &head, 48000, 512, 0, 0.5, 440.0, 1));
}

TEST (Processor, ProcessBlockAllocatesNothingInRealtimeOrOffline)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    for (bool offline : { false, true })
        for (int block : { 1, 64, 512, 8192, 20000 }) // 20000: larger than announced and than one FIFO push
        {
            prepare (*p, 44100, juce::jmin (block, 4096), offline);
            juce::AudioBuffer<float> buffer (2, block);
            buffer.clear();
            juce::MidiBuffer midi;
            head.playAt (0, 44100);
            p->processBlock (buffer, midi); // first call outside the counter
            ScopedAllocationCounter counter;
            for (int i = 0; i < 20; ++i)
            {
                head.playAt (juce::int64 (i + 1) * block, 44100);
                p->processBlock (buffer, midi);
            }
            EXPECT_EQ (counter.count(), 0u) << "block " << block << (offline ? " offline" : " realtime");
        }
    p->setPlayHead (nullptr);
    juce::AudioBuffer<float> buffer (2, 512);
    juce::MidiBuffer midi;
    ScopedAllocationCounter counter;
    p->processBlock (buffer, midi);
    EXPECT_EQ (counter.count(), 0u) << "without a play head";
}

TEST (Processor, FilesAudioAtItsTimelinePosition)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 48000, 512);
    play (*p, &head, 48000, 512, 48000, 2.0, 440.0); // from 1 s to 3 s
    p->writer().drain();
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 3.0, 0.001);
    EXPECT_LT (toneError (p->timeline(), 0.0, 0.99, 0.0), 1.0e-6) << "nothing before the first block";
    const double error = toneError (p->timeline(), 1.05, 2.95, 440.0);
    std::printf ("[ measured ] 48 kHz -> 22.05 kHz capture of a 440 Hz tone: RMS error %.2e (amplitude 0.475)\n",
                 error);
    EXPECT_LT (error, 0.01);
}

TEST (Processor, ReplayingASectionReplacesItAndMarksItChanged)
{
    FakePlayHead head;
    auto p = capturingOnly (head, 256);
    play (*p, &head, 44100, 256, 0, 3.0, 440.0);
    p->writer().drain();
    p->timeline().takeChangedFrom();
    play (*p, &head, 44100, 256, 44100, 1.0, 660.0); // 1 s to 2 s again, other music
    p->writer().drain();
    // 0.02: the anti-aliasing low-pass's phase at 660 Hz, after compensating its low-frequency delay.
    EXPECT_LT (toneError (p->timeline(), 1.05, 1.95, 660.0), 0.02);
    EXPECT_LT (toneError (p->timeline(), 2.05, 2.95, 440.0), 0.02) << "after the replayed section";
    const auto changed = p->timeline().takeChangedFrom();
    EXPECT_NEAR (double (changed) / CaptureTimeline::rate, 1.0, 0.05);
}

TEST (Processor, LoopingTheSameMusicIsNotAChange)
{
    FakePlayHead head;
    auto p = capturingOnly (head, 512);
    for (int pass = 0; pass < 3; ++pass)
        play (*p, &head, 44100, 512, 44100, 1.0, 440.0); // a loop over 1 s .. 2 s
    p->writer().drain();
    EXPECT_EQ (p->timeline().takeChangedFrom(), -1);
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 2.0, 0.001);
}

TEST (Processor, AJumpForwardLeavesSilenceBetween)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 44100, 512);
    play (*p, &head, 44100, 512, 0, 1.0, 440.0);
    play (*p, &head, 44100, 512, 44100 * 5, 1.0, 440.0);
    p->writer().drain();
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 6.0, 0.001);
    EXPECT_LT (toneError (p->timeline(), 1.1, 4.9, 0.0), 1.0e-6);
    EXPECT_LT (toneError (p->timeline(), 5.05, 5.95, 440.0), 0.01);
}

TEST (Processor, MusicFirstCapturedInAGapLeftByAJumpIsAChangeSilenceThereIsNot)
{
    FakePlayHead head;
    auto p = capturingOnly (head, 512);
    play (*p, &head, 44100, 512, 44100 * 3, 1.0, 440.0); // the host starts at 3 s: 0-3 s read as silence
    p->writer().drain();
    p->timeline().takeChangedFrom();
    play (*p, &head, 44100, 512, 44100 * 2, 0.5, 0.0); // silence filed at 2-2.5 s: nothing new there
    p->writer().drain();
    EXPECT_EQ (p->timeline().takeChangedFrom(), -1);
    play (*p, &head, 44100, 512, 44100, 0.5, 440.0); // music at 1-1.5 s, where silence was read
    p->writer().drain();
    EXPECT_NEAR (double (p->timeline().takeChangedFrom()) / CaptureTimeline::rate, 1.0, 0.05);
}

TEST (Processor, WithoutAPlayHeadTheTimelineRunsFree)
{
    auto p = makeProcessor();
    prepare (*p, 48000, 480);
    play (*p, nullptr, 48000, 480, 0, 2.0, 440.0);
    p->writer().drain();
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 2.0, 0.001);
    EXPECT_LT (toneError (p->timeline(), 0.05, 1.95, 440.0), 0.01);
}

TEST (Processor, AStoppedHostsSilenceIsNotFiled)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 44100, 512);
    play (*p, &head, 44100, 512, 0, 1.0, 440.0);
    juce::AudioBuffer<float> silence (2, 512);
    silence.clear();
    juce::MidiBuffer midi;
    head.info.setIsPlaying (false);
    for (int i = 0; i < 100; ++i)
        p->processBlock (silence, midi);
    p->writer().drain();
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 1.0, 0.001);
}

TEST (Processor, RateAndBlockSizeChangeWithoutReleaseResources)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 44100, 512);
    play (*p, &head, 44100, 512, 0, 1.0, 440.0);
    prepare (*p, 96000, 64); // no releaseResources in between
    play (*p, &head, 96000, 64, 96000, 1.0, 440.0);
    prepare (*p, 22050, 8192);
    play (*p, &head, 22050, 8192, 44100, 1.0, 440.0);
    p->writer().drain();
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 3.0, 0.001);
    EXPECT_LT (toneError (p->timeline(), 0.05, 2.95, 440.0), 0.02);
}

TEST (Processor, OfflineRenderingNeverDropsABlock)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 192000, 8192, true);
    play (*p, &head, 192000, 8192, 0, 40.0, 440.0); // 40 s at 192 kHz: four times the FIFO, faster than real time
    p->writer().drain();
    EXPECT_EQ (p->droppedBlocks(), 0);
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 40.0, 0.001);
}

TEST (Processor, RealtimeOverloadDropsBlocksButNeverBlocks)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 192000, 8192, false);
    p->writer().stop(); // nobody drains: the FIFO fills
    play (*p, &head, 192000, 8192, 0, 20.0, 440.0);
    EXPECT_GT (p->droppedBlocks(), 0);
}

TEST (Processor, GeneratesMotionForCapturedAudio)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 44100, 512);
    play (*p, &head, 44100, 512, 0, 3.0, 440.0);
    EXPECT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 90; }))
        << "frames " << p->worker().motion()->frames;
    EXPECT_EQ (p->worker().status().state, WorkerStatus::State::ready);
}

namespace
{
/** A generator that fails on demand. */
class FailingGenerator : public ProceduralGenerator
{
public:
    ModelInfo info() const override { return { "failing", "", "" }; }
    Motion extend (const Motion&, const AudioSpan&, int, const GenerationSettings&, const std::function<void (float)>&,
                   const std::atomic<bool>&) override
    {
        throw std::runtime_error ("the mel holds NaN (test)");
    }
};
} // namespace

TEST (Processor, AGeneratorErrorBecomesAStatusMessage)
{
    IctusProcessor p ({}, std::make_unique<FailingGenerator>());
    FakePlayHead head;
    p.setPlayHead (&head);
    prepare (p, 44100, 512);
    play (p, &head, 44100, 512, 0, 1.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p.worker().status().state == WorkerStatus::State::error; }));
    EXPECT_NE (p.worker().status().text.find ("the mel holds NaN"), std::string::npos) << p.worker().status().text;
}

TEST (Processor, ABadModelFileIsRefusedWithItsReasonAndThePreviousModelStays)
{
    auto p = makeProcessor();
    const auto before = p->worker().model().id;
    p->loadModel ("/nonexistent/model.ictus");
    ASSERT_TRUE (waitFor ([&] { return p->worker().status().notice.find ("refused") != std::string::npos; }));
    EXPECT_NE (p->worker().status().notice.find ("not a model (test loader)"), std::string::npos)
        << p->worker().status().notice;
    EXPECT_EQ (p->worker().model().id, before);
}

TEST (Processor, ReCapturedSectionsAreRegenerated)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 44100, 512);
    play (*p, &head, 44100, 512, 0, 4.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 120; }));
    const auto produced = p->worker().generatedFrames();
    play (*p, &head, 44100, 512, 44100 * 2, 1.0, 1000.0); // 2 s .. 3 s again, other music
    ASSERT_TRUE (
        waitFor ([&] { return p->worker().generatedFrames() >= produced + 60 && p->worker().motion()->frames == 120; }))
        << "produced " << produced << " now " << p->worker().generatedFrames() << " frames "
        << p->worker().motion()->frames << " changed " << p->timeline().takeChangedFrom();
    EXPECT_GE (p->worker().generatedFrames() - produced, 60) << "at least frames 60..119 again";
}

namespace
{
/** A generator that notes the earliest changed sample the worker told it of. */
class ChangeNotingGenerator : public ProceduralGenerator
{
public:
    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override
    {
        if (audio.changedFrom >= 0)
            changedFrom = audio.changedFrom, ++told;
        return ProceduralGenerator::extend (sofar, audio, targetFrames, settings, progress, cancel);
    }
    std::atomic<std::int64_t> changedFrom { -1 };
    std::atomic<int> told { 0 };
};
} // namespace

TEST (Processor, TheGeneratorIsToldOnceWhereTheAudioChanged)
{
    auto generator = std::make_unique<ChangeNotingGenerator>();
    auto* noted = generator.get();
    IctusProcessor p ({}, std::move (generator));
    FakePlayHead head;
    p.setPlayHead (&head);
    prepare (p, 44100, 512);
    play (p, &head, 44100, 512, 0, 4.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p.worker().motion()->frames == 120; }));
    EXPECT_EQ (noted->told.load(), 0) << "audio heard once is no change";
    play (p, &head, 44100, 512, 44100 * 2, 1.0, 1000.0); // 2 s .. 3 s again, other music
    ASSERT_TRUE (waitFor ([&] { return noted->told.load() > 0 && p.worker().motion()->frames == 120; }));
    p.writer().drain();
    ASSERT_TRUE (waitFor ([&] { return p.timeline().end() > 0 && p.worker().motion()->frames == 120; }));
    EXPECT_GE (noted->changedFrom.load(), std::int64_t (1.95 * CaptureTimeline::rate));
    EXPECT_LE (noted->changedFrom.load(), std::int64_t (3.0 * CaptureTimeline::rate));
    const int told = noted->told.load();
    play (p, &head, 44100, 512, 44100 * 4, 1.0, 440.0); // new audio after the end: no change
    ASSERT_TRUE (waitFor ([&] { return p.worker().motion()->frames == 150; }));
    EXPECT_EQ (noted->told.load(), told) << "a change is told once, to the next call only";
}

TEST (Processor, TurningGuidanceRemakesTheMotionOnlyWithAModelThatReadsIt)
{
    auto p = makeProcessor (namedGenerators());
    FakePlayHead head;
    p->setPlayHead (&head);
    prepare (*p, 44100, 512);
    play (*p, &head, 44100, 512, 0, 4.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 120; }));
    auto produced = p->worker().generatedFrames();
    setParameter (*p, "guidance", 5.0f); // polled by the worker before or with the next second
    play (*p, &head, 44100, 512, 44100 * 4, 1.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 150; }));
    EXPECT_EQ (p->worker().generatedFrames(), produced + 30) << "the stand-in reads no guidance: only the new second";

    p->loadModel ("/models/guided.ictus"); // a new model remakes everything
    ASSERT_TRUE (waitFor ([&] { return p->worker().generatedFrames() >= produced + 30 + 150; }));
    ASSERT_TRUE (waitFor ([&] { return p->worker().status().state == WorkerStatus::State::ready; }));
    produced = p->worker().generatedFrames();
    setParameter (*p, "guidance", 3.0f);
    EXPECT_TRUE (waitFor ([&] { return p->worker().generatedFrames() >= produced + 150; }))
        << "a model that reads guidance is remade with it";
}
