// The beats the model follows in the plugin: the worker publishes them with the motion, the editor's timeline shows
// them (TimelineTests.cpp) and its Export beats button writes them as `ictus beats` does.

#include "PluginEditor.h"
#include "PluginTestSupport.h"
#include "data/BeatFile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <mutex>

using namespace ictus;
using namespace ictus::test;

namespace
{
/** A processor whose generator reports beats, prepared at 44.1 kHz / 512 with the play head. */
std::unique_ptr<IctusProcessor> beatProcessor (FakePlayHead& head, BeatReportingGenerator*& generator)
{
    auto g = std::make_unique<BeatReportingGenerator>();
    generator = g.get();
    auto p = std::make_unique<IctusProcessor> (GeneratorFactory {}, std::move (g));
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (44100, 512);
    p->prepareToPlay (44100, 512);
    return p;
}

/** Whether the worker's published beats are those the generator's calls so far give. */
bool publishedAsCalled (IctusProcessor& p, const BeatReportingGenerator& g)
{
    const auto want = BeatReportingGenerator::expected (g.made());
    const auto got = p.worker().followedBeats();
    return got->seconds == want.seconds && got->indexInBar == want.indexInBar && got->beatsPerBar == want.beatsPerBar;
}

/** The editor's button with this label. */
juce::Button* buttonNamed (IctusEditor& editor, const juce::String& text)
{
    for (auto* child : editor.getChildren())
        if (auto* b = dynamic_cast<juce::Button*> (child); b != nullptr && b->getButtonText() == text)
            return b;
    return nullptr;
}
} // namespace

TEST (FollowedBeats, TheWorkerPublishesTheBeatsEachCallFollowedOverTheFramesItMade)
{
    FakePlayHead head;
    BeatReportingGenerator* g = nullptr;
    auto p = beatProcessor (head, g);
    EXPECT_TRUE (p->worker().followedBeats()->seconds.empty()) << "no motion, no beats";
    play (*p, &head, 44100, 512, 0, 2.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 60; }));
    play (*p, &head, 44100, 512, 88200, 1.0, 440.0); // one more second: at least one more call
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 90 && publishedAsCalled (*p, *g); }))
        << p->worker().followedBeats()->seconds.size() << " beats published";
    const auto calls = g->made();
    ASSERT_GE (calls.size(), 2u);
    const auto beats = p->worker().followedBeats();
    EXPECT_GE (beats->seconds.size(), 5u) << "about a beat every half second of the 3 s of motion";
    EXPECT_LT (beats->seconds.back(), 3.0) << "none beyond the motion, though the generator reported more";
    EXPECT_TRUE (beats->hasBars());
    p->setPlayHead (nullptr);
}

TEST (FollowedBeats, ARecapturedSectionTakesItsNewGenerationsBeatsAndKeepsTheOnesBefore)
{
    FakePlayHead head;
    BeatReportingGenerator* g = nullptr;
    auto p = beatProcessor (head, g);
    play (*p, &head, 44100, 512, 0, 4.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 120 && publishedAsCalled (*p, *g); }));
    const auto before = *p->worker().followedBeats();
    const auto callsBefore = g->made().size();
    play (*p, &head, 44100, 512, 44100 * 2, 1.0, 1000.0); // 2 s .. 3 s again, other music
    auto regenerated = [&]
    {
        const auto calls = g->made();
        return calls.size() > callsBefore && calls.back().first < 90 && calls.back().end == 120;
    };
    ASSERT_TRUE (
        waitFor ([&] { return regenerated() && p->worker().motion()->frames == 120 && publishedAsCalled (*p, *g); }));
    const auto after = *p->worker().followedBeats();
    const auto calls = g->made();
    const std::vector<BeatReportingGenerator::Call> again (calls.begin() + std::ptrdiff_t (callsBefore), calls.end());
    const double cut =
        std::min_element (again.begin(), again.end(), [] (auto& a, auto& b) { return a.first < b.first; })->first
        / 30.0;
    auto fromAgain = [&] (double t)
    {
        return std::any_of (again.begin(), again.end(),
                            [t] (auto& c) { return std::count (c.grid.seconds.begin(), c.grid.seconds.end(), t) > 0; });
    };
    std::vector<double> kept, keptAfter;
    std::copy_if (before.seconds.begin(), before.seconds.end(), std::back_inserter (kept),
                  [&] (double t) { return t < cut; });
    std::copy_if (after.seconds.begin(), after.seconds.end(), std::back_inserter (keptAfter),
                  [&] (double t) { return t < cut; });
    EXPECT_EQ (keptAfter, kept) << "the beats before the re-captured frames stay";
    ASSERT_GT (after.seconds.size(), kept.size());
    for (auto t = after.seconds.begin() + std::ptrdiff_t (kept.size()); t != after.seconds.end(); ++t)
        EXPECT_TRUE (fromAgain (*t)) << *t << " s: from the new generation's grids";
    p->setPlayHead (nullptr);
}

TEST (FollowedBeats, AMotionGivenWithoutBeatsHasNoKnownBeats)
{
    FakePlayHead head;
    BeatReportingGenerator* g = nullptr;
    auto p = beatProcessor (head, g);
    play (*p, &head, 44100, 512, 0, 2.0, 440.0);
    ASSERT_TRUE (
        waitFor ([&] { return p->worker().motion()->frames == 60 && ! p->worker().followedBeats()->seconds.empty(); }));
    p->worker().setMotion (*p->worker().motion());
    EXPECT_TRUE (p->worker().followedBeats()->seconds.empty()) << "the beats of motion made elsewhere are not known";
    p->setPlayHead (nullptr);
}

TEST (FollowedBeats, AReopenedProjectShowsAndExportsTheBeatsItsMotionFollows)
{
    FakePlayHead head;
    BeatReportingGenerator* g = nullptr;
    auto p = beatProcessor (head, g);
    play (*p, &head, 44100, 512, 0, 2.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 60 && publishedAsCalled (*p, *g); }));
    const auto saved = *p->worker().followedBeats();
    ASSERT_TRUE (saved.hasBars());
    juce::MemoryBlock state;
    p->getStateInformation (state);
    p->setPlayHead (nullptr);

    auto reopened = makeProcessor();
    reopened->setStateInformation (state.getData(), int (state.getSize()));
    EXPECT_TRUE (reopened->stateMessage().isEmpty()) << reopened->stateMessage();
    const auto beats = reopened->worker().followedBeats();
    EXPECT_EQ (beats->seconds, saved.seconds);
    EXPECT_EQ (beats->indexInBar, saved.indexInBar);
    EXPECT_EQ (beats->beatsPerBar, saved.beatsPerBar);
    IctusEditor editor (*reopened);
    editor.refresh();
    auto* exportBeats = buttonNamed (editor, "Export beats");
    ASSERT_NE (exportBeats, nullptr);
    EXPECT_EQ (exportBeats->isEnabled(), ExportJob::available())
        << "the reopened project's beats can be exported at once";
}

TEST (FollowedBeats, ExportBeatsWritesTheListTheLabelsAndTheTempoMapOfTheFollowedBeats)
{
    if (! ExportJob::available())
        GTEST_SKIP() << "this build has no exporters (ICTUS_PLUGIN_LINK_ENGINE=OFF)";
    FakePlayHead head;
    BeatReportingGenerator* g = nullptr;
    auto p = beatProcessor (head, g);
    play (*p, &head, 44100, 512, 0, 3.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 90 && publishedAsCalled (*p, *g); }));
    const auto beats = *p->worker().followedBeats();
    ASSERT_GE (beats.seconds.size(), 2u);
    IctusEditor editor (*p);
    const auto dir = juce::File (tempDir ("plugin-beats"));
    editor.exportBeatsTo (dir.getChildFile ("take.beats.txt"));
    EXPECT_TRUE (editor.statusText().contains ("Exported beats")) << editor.statusText();
    const auto stem = dir.getChildFile ("take").getFullPathName().toStdString();
    const auto list = readBeatFile (stem + ".beats.txt");
    ASSERT_EQ (list.seconds.size(), beats.seconds.size());
    for (std::size_t i = 0; i < beats.seconds.size(); ++i)
        EXPECT_NEAR (list.seconds[i], beats.seconds[i], 0.0005) << "beat " << i << " (the list keeps milliseconds)";
    EXPECT_EQ (list.indexInBar, beats.indexInBar);
    EXPECT_EQ (readBeatFile (stem + ".labels.txt").seconds.size(), beats.seconds.size()) << "the Audacity labels";
    juce::MemoryBlock midi;
    ASSERT_TRUE (juce::File (stem + ".tempo.mid").loadFileAsData (midi));
    EXPECT_EQ (juce::String::fromUTF8 (static_cast<const char*> (midi.getData()), 4), "MThd") << "a Standard MIDI File";
    p->setPlayHead (nullptr);
}

TEST (FollowedBeats, ABeatExportThatCannotBeWrittenSaysWhyInTheStatusLine)
{
    if (! ExportJob::available())
        GTEST_SKIP() << "this build has no exporters (ICTUS_PLUGIN_LINK_ENGINE=OFF)";
    FakePlayHead head;
    BeatReportingGenerator* g = nullptr;
    auto p = beatProcessor (head, g);
    play (*p, &head, 44100, 512, 0, 2.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().followedBeats()->seconds.size() >= 2; }));
    IctusEditor editor (*p);
    const auto file = juce::File (tempDir ("plugin-beats-bad")).getChildFile ("a-file");
    ASSERT_TRUE (file.replaceWithText ("not a folder"));
    EXPECT_NO_THROW (editor.exportBeatsTo (file.getChildFile ("take")));
    EXPECT_TRUE (editor.statusText().contains ("Beat export failed")) << editor.statusText();
    p->setPlayHead (nullptr);
}

TEST (FollowedBeats, ExportBeatsIsDisabledWithoutFollowedBeats)
{
    FakePlayHead head;
    auto plain = playedProcessor (head, 2.0); // the procedural generator follows no beats
    ASSERT_TRUE (waitFor ([&] { return plain->worker().motion()->frames == 60; }));
    IctusEditor editor (*plain);
    editor.refresh();
    auto* button = buttonNamed (editor, "Export beats");
    ASSERT_NE (button, nullptr);
    EXPECT_FALSE (button->isEnabled());
    plain->setPlayHead (nullptr);
    if (! ExportJob::available())
        return;
    BeatReportingGenerator* g = nullptr;
    auto p = beatProcessor (head, g);
    play (*p, &head, 44100, 512, 0, 2.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().followedBeats()->seconds.size() >= 2; }));
    IctusEditor withBeats (*p);
    withBeats.refresh();
    EXPECT_TRUE (buttonNamed (withBeats, "Export beats")->isEnabled()) << "enabled once there are beats";
    p->setPlayHead (nullptr);
}
