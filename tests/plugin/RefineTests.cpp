// Refining a streamed take: while the host plays, the worker extends the motion a few frames at a time (drafts);
// once the host has stopped, a model that asks for it (ModelInfo::refinesStreams) conducts the drafts again in
// whole windows and the refined motion replaces them.

#include "PluginTestSupport.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

using namespace ictus;
using namespace ictus::test;

namespace
{
/** The beat-reporting stand-in marking every frame it adds with its call's number (the nose's x); each call takes
    50 ms, as a model's takes a while. */
class CallMarkingGenerator : public BeatReportingGenerator
{
public:
    explicit CallMarkingGenerator (bool refines) : refinesStreams (refines) {}

    ModelInfo info() const override { return { "marking", "", "", false, refinesStreams }; }

    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override
    {
        if (audio.reconducting && holdRefining)
            return hold (sofar, progress, cancel);
        auto m = BeatReportingGenerator::extend (sofar, audio, targetFrames, settings, progress, cancel);
        const int number = int (made().size()) - 1;
        for (int f = sofar.frames; f < m.frames; ++f)
            m.xy[std::size_t (f) * layout::joints * 2] = float (number);
        juce::Thread::sleep (50); // long enough to see what the worker says while it runs
        return m;
    }

    std::atomic<bool> holdRefining { false }; ///< a refining call runs (telling its progress) until cancelled
    std::atomic<int> held { 0 }, cancelledHolds { 0 };

private:
    /** Up to 10 s of progress without motion, or until cancelled or let go. */
    Motion hold (const Motion& sofar, const std::function<void (float)>& progress, const std::atomic<bool>& cancel)
    {
        ++held;
        for (int i = 0; i < 1000 && ! cancel.load() && holdRefining; ++i)
        {
            progress (float (i) / 1000.0f);
            juce::Thread::sleep (10);
        }
        cancelledHolds += cancel.load() ? 1 : 0;
        return sofar;
    }

    bool refinesStreams;
};

struct Rig
{
    CallMarkingGenerator* generator = nullptr;
    std::unique_ptr<IctusProcessor> processor;
    FakePlayHead head;
};

std::unique_ptr<Rig> makeRig (bool refines)
{
    auto rig = std::make_unique<Rig>();
    auto generator = std::make_unique<CallMarkingGenerator> (refines);
    rig->generator = generator.get();
    rig->processor = std::make_unique<IctusProcessor> (GeneratorFactory {}, std::move (generator));
    rig->processor->worker().setRefineDelay (-1.0); // never until the test says so
    rig->processor->setPlayHead (&rig->head);
    rig->processor->setRateAndBufferSizeDetails (44100, 512);
    rig->processor->prepareToPlay (44100, 512);
    return rig;
}

/** Plays [from, to) seconds half a second at a time, each conducted before the next comes, as a host plays. */
bool playInDrafts (Rig& rig, double from, double to)
{
    for (double t = from; t < to - 1e-9; t += 0.5)
    {
        play (*rig.processor, &rig.head, 44100, 512, juce::int64 (t * 44100), 0.5, 440.0);
        const int frames = int (std::lround ((t + 0.5) * layout::motionFps));
        if (! waitFor ([&] { return rig.processor->worker().motion()->frames == frames; }))
            return false;
    }
    return true;
}

/** The call number that made each frame of the motion. */
std::vector<int> makers (const Motion& m)
{
    std::vector<int> out;
    for (int f = 0; f < m.frames; ++f)
        out.push_back (int (m.xy[std::size_t (f) * layout::joints * 2]));
    return out;
}

/** Asks for a glTF export and expects it to say that it waits for the refinement. */
juce::File startExportThatWaits (IctusProcessor& p, const std::string& name)
{
    const auto file = juce::File (tempDir (name)).getChildFile ("take.glb");
    EXPECT_TRUE (p.startExport (file, false));
    EXPECT_TRUE (waitFor ([&] { return p.exporter().message().contains ("waits for the refinement"); }))
        << p.exporter().message();
    return file;
}

/** Waits for the export to end and expects the refined take written, not `streamed` (the live one shown when asked). */
void expectRefinedTakeExported (IctusProcessor& p, const std::vector<int>& streamed)
{
    ASSERT_TRUE (waitFor ([&] { return ! p.exporter().running(); }, 60000));
    EXPECT_TRUE (p.exporter().message().startsWith ("Exported")) << p.exporter().message();
    EXPECT_FALSE (p.worker().isRefining());
    EXPECT_EQ (p.worker().draftFrom(), -1);
    const auto written = makers (p.exporter().writtenMotion());
    EXPECT_NE (written, streamed) << "not the live take";
    EXPECT_EQ (written, makers (*p.worker().motion())) << "the refined take";
}
} // namespace

TEST (Refine, OnceTheHostStopsTheDraftsAreConductedAgainAndReplaceTheStream)
{
    auto rig = makeRig (true);
    auto& worker = rig->processor->worker();
    ASSERT_TRUE (playInDrafts (*rig, 0.0, 4.0));
    EXPECT_EQ (worker.draftFrom(), 0);
    EXPECT_EQ (worker.refineFrom(), 0) << "to be refined (the timeline draws it so)";
    const auto streamedCalls = rig->generator->made().size();
    EXPECT_GE (streamedCalls, 8u) << "a call for each half second";

    worker.setRefineDelay (0.05);
    ASSERT_TRUE (waitFor ([&] { return worker.draftFrom() == -1; }));
    const auto calls = rig->generator->made();
    ASSERT_EQ (calls.size(), streamedCalls + 1) << "4 s refined in one extension";
    EXPECT_EQ (calls.back().first, 0);
    EXPECT_EQ (calls.back().end, 120);
    const auto motion = worker.motion();
    EXPECT_EQ (makers (*motion), std::vector<int> (120, int (streamedCalls))) << "every frame the refined one";
    const auto beats = worker.followedBeats();
    ASSERT_FALSE (beats->seconds.empty());
    EXPECT_NEAR (beats->seconds.front(), 0.01 * double (streamedCalls % 40), 1e-9) << "the refining call's beats";
    EXPECT_TRUE (waitFor ([&] { return worker.status().text == "Ready"; })) << worker.status().text;

    worker.setRefineDelay (-1.0);
    ASSERT_TRUE (playInDrafts (*rig, 4.0, 5.0)); // the host plays on: drafts after the refined motion
    EXPECT_EQ (worker.draftFrom(), 120);
    worker.setRefineDelay (0.05);
    ASSERT_TRUE (waitFor ([&] { return worker.draftFrom() == -1; }));
    const auto after = makers (*worker.motion());
    ASSERT_EQ (after.size(), 150u);
    EXPECT_EQ (std::vector<int> (after.begin(), after.begin() + 120), makers (*motion)) << "refined frames kept";
    EXPECT_EQ (rig->generator->made().back().first, 120) << "only the new drafts refined";
}

TEST (Refine, ALongTakeIsRefinedInTenSecondExtensionsAndReplacedOnlyWhenAllAreMade)
{
    auto rig = makeRig (true);
    auto& worker = rig->processor->worker();
    ASSERT_TRUE (playInDrafts (*rig, 0.0, 12.0));
    const auto streamedCalls = int (rig->generator->made().size());
    const auto streamed = makers (*worker.motion());
    std::vector<std::vector<int>> seen; // every motion published while refining
    bool said = false;                  // the status line said so
    worker.setRefineDelay (0.05);
    ASSERT_TRUE (waitFor (
        [&]
        {
            seen.push_back (makers (*worker.motion()));
            said = said || worker.status().text.rfind ("Refining, ", 0) == 0;
            return worker.draftFrom() == -1;
        }));
    EXPECT_TRUE (said);
    const auto calls = rig->generator->made();
    ASSERT_EQ (int (calls.size()), streamedCalls + 2);
    EXPECT_EQ (calls[std::size_t (streamedCalls)].first, 0);
    EXPECT_EQ (calls[std::size_t (streamedCalls)].end, GenerationWorker::refineFrames);
    EXPECT_EQ (calls.back().first, GenerationWorker::refineFrames);
    EXPECT_EQ (calls.back().end, 360);
    const auto refined = makers (*worker.motion());
    ASSERT_EQ (refined.size(), 360u);
    EXPECT_EQ (refined.front(), streamedCalls);
    EXPECT_EQ (refined.back(), streamedCalls + 1);
    for (const auto& m : seen)
        EXPECT_TRUE (m == streamed || m == refined) << "never half refined";
}

TEST (Refine, AModelThatKeepsItsStreamAndARestoredMotionAreNotRefined)
{
    auto rig = makeRig (false);
    auto& worker = rig->processor->worker();
    ASSERT_TRUE (playInDrafts (*rig, 0.0, 2.0));
    const auto calls = rig->generator->made().size();
    worker.setRefineDelay (0.05);
    juce::Thread::sleep (400);
    EXPECT_EQ (rig->generator->made().size(), calls);
    EXPECT_EQ (worker.draftFrom(), 0) << "drafts, kept";
    EXPECT_EQ (worker.refineFrom(), -1);

    auto refining = makeRig (true);
    refining->processor->worker().setMotion (*worker.motion());
    EXPECT_EQ (refining->processor->worker().draftFrom(), -1) << "a restored motion is taken as it is";
}

TEST (Refine, PlayResumedDuringARefiningExtensionCancelsItAndTheTakeIsRefinedAtTheNextStop)
{
    auto rig = makeRig (true);
    auto& worker = rig->processor->worker();
    ASSERT_TRUE (playInDrafts (*rig, 0.0, 4.0));
    rig->generator->holdRefining = true;
    worker.setRefineDelay (0.05);
    ASSERT_TRUE (waitFor ([&] { return rig->generator->held.load() == 1; }));
    worker.setRefineDelay (-1.0); // no second refinement until the held one is let go
    ASSERT_TRUE (playInDrafts (*rig, 4.0, 4.5)) << "the stream goes on";
    EXPECT_EQ (rig->generator->cancelledHolds.load(), 1) << "the refining extension cancelled, not waited for";
    EXPECT_EQ (worker.draftFrom(), 0) << "still the streamed take";
    play (*rig->processor, &rig->head, 44100, 512, juce::int64 (4.5 * 44100), 0.01, 440.0); // less than a frame more
    ASSERT_TRUE (waitFor ([&] { return rig->processor->timeline().end() > 135 * samplesPerMotionFrame; }));

    rig->generator->holdRefining = false;
    worker.setRefineDelay (0.05);
    ASSERT_TRUE (waitFor ([&] { return worker.draftFrom() == -1; }));
    const auto calls = rig->generator->made();
    EXPECT_EQ (calls.back().first, 0);
    EXPECT_EQ (calls.back().end, 135);
    EXPECT_TRUE (calls.back().again) << "the refinement says it conducts heard audio again";
    EXPECT_FALSE (calls.front().again) << "the stream does not";
    EXPECT_EQ (calls.back().audioEnd, calls[calls.size() - 2].audioEnd)
        << "over the audio the stream heard, not the samples after its last frame (a restart of the mel)";
}

TEST (Refine, SwitchedOffTheTakeIsKeptAsMadeLiveAndSwitchedOnItIsRefined)
{
    auto rig = makeRig (true);
    auto& p = *rig->processor;
    auto& worker = p.worker();
    EXPECT_TRUE (p.settings().refine) << "on by default";
    p.parameters().getParameter ("refine")->setValueNotifyingHost (0.0f);
    ASSERT_TRUE (playInDrafts (*rig, 0.0, 2.0));
    const auto calls = rig->generator->made().size();
    const auto streamed = makers (*worker.motion());
    worker.setRefineDelay (0.05);
    juce::Thread::sleep (400);
    EXPECT_EQ (rig->generator->made().size(), calls);
    EXPECT_EQ (makers (*worker.motion()), streamed);
    EXPECT_EQ (worker.draftFrom(), 0);
    EXPECT_EQ (worker.refineFrom(), -1) << "kept as made live";

    p.parameters().getParameter ("refine")->setValueNotifyingHost (1.0f);
    ASSERT_TRUE (waitFor ([&] { return worker.draftFrom() == -1; }));
    EXPECT_EQ (rig->generator->made().size(), calls + 1) << "refined, not generated again from the start";
    EXPECT_EQ (makers (*worker.motion()), std::vector<int> (60, int (calls)));
}

TEST (Refine, APartCapturedAgainWithOtherMusicCancelsARefiningExtension)
{
    auto rig = makeRig (true);
    auto& worker = rig->processor->worker();
    ASSERT_TRUE (playInDrafts (*rig, 0.0, 4.0));
    const auto streamedCalls = rig->generator->made().size();
    rig->generator->holdRefining = true;
    worker.setRefineDelay (0.05);
    ASSERT_TRUE (waitFor ([&] { return rig->generator->held.load() == 1; }));
    worker.setRefineDelay (-1.0);
    play (*rig->processor, &rig->head, 44100, 512, 44100, 1.0, 660.0); // 1-2 s again, other music: no new end
    ASSERT_TRUE (waitFor ([&] { return rig->generator->cancelledHolds.load() == 1; }))
        << "the refining extension cancelled, not waited for";
    ASSERT_TRUE (waitFor ([&] { return rig->generator->made().size() > streamedCalls; }));
    const auto again = rig->generator->made()[streamedCalls];
    EXPECT_FALSE (again.again) << "the changed part conducted as the stream conducts it";
    EXPECT_NEAR (again.first, 30, 2) << "from the change at 1 s";
}

/** Exports of a streamed take: a refining model's rig after two seconds played in drafts. */
class RefineExport : public ::testing::Test
{
protected:
    void SetUp() override
    {
        if (! ExportJob::available())
            GTEST_SKIP() << "this build has no exporters (ICTUS_PLUGIN_LINK_ENGINE=OFF)";
        rig = makeRig (true);
        ASSERT_TRUE (playInDrafts (*rig, 0.0, 2.0));
        streamed = makers (*rig->processor->worker().motion());
    }

    std::unique_ptr<Rig> rig;
    std::vector<int> streamed; ///< the live take, made in drafts
};

TEST_F (RefineExport, AnExportAskedForWhileTheTakeIsRefinedWaitsAndWritesTheRefinedTake)
{
    auto& p = *rig->processor;
    auto& worker = p.worker();
    rig->generator->holdRefining = true;
    worker.setRefineDelay (0.05);
    ASSERT_TRUE (waitFor ([&] { return rig->generator->held.load() == 1; }));
    EXPECT_TRUE (worker.isRefining());
    const auto file = startExportThatWaits (p, "plugin-export-refining");
    EXPECT_TRUE (p.exporter().running());

    rig->generator->holdRefining = false; // the refinement goes on and publishes the refined take
    expectRefinedTakeExported (p, streamed);
    EXPECT_GT (file.getSize(), 1000);
}

TEST_F (RefineExport, AnExportAskedForAfterTheStopButBeforeTheRefinementStartsWaitsForTheRefinedTake)
{
    auto& p = *rig->processor;
    auto& worker = p.worker();
    ASSERT_TRUE (waitFor ([&] { return p.timeline().secondsSinceAudio() >= GenerationWorker::quietSeconds; }));
    worker.setRefineDelay (3.0); // the host has stopped; the refinement is still seconds away
    ASSERT_FALSE (worker.isRefining());
    EXPECT_TRUE (waitFor ([&] { return worker.refinementComing(); })) << "the worker's next step sees the stop";
    startExportThatWaits (p, "plugin-export-before-refining");
    expectRefinedTakeExported (p, streamed);
}

TEST_F (RefineExport, AnExportAskedForWhileTheHostPlaysOnWritesTheTakeAsItIs)
{
    auto& p = *rig->processor;
    auto& worker = p.worker();
    worker.setRefineDelay (0.05);
    std::atomic<bool> playing { true };
    std::thread host (
        [&] // plays on in real time, 10 ms blocks, as a host's audio thread does
        {
            for (int i = 0; playing && i < 3000; ++i)
            {
                play (p, &rig->head, 44100, 441, juce::int64 (2.0 * 44100) + i * 441, 0.01, 440.0);
                juce::Thread::sleep (10);
            }
        });
    const bool playsOn = waitFor ([&] { return p.timeline().end() > 2 * CaptureTimeline::rate; });
    const bool started =
        playsOn // no ASSERT before the join: a joinable thread's destructor would end the binary
        && p.startExport (juce::File (tempDir ("plugin-export-playing")).getChildFile ("take.glb"), false);
    const bool finished = started && waitFor ([&] { return ! p.exporter().running(); }, 20000);
    playing = false;
    host.join();
    ASSERT_TRUE (finished) << "waited for a refinement that the playing host never lets start: "
                           << p.exporter().message();
    EXPECT_TRUE (p.exporter().message().startsWith ("Exported")) << p.exporter().message();
    EXPECT_GE (p.exporter().writtenMotion().frames, 60);
}
