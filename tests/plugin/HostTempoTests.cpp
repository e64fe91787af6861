// The host's tempo map: beats and bars from the transport of the captured blocks, and what the worker hands on.

#include "HostTempoMap.h"
#include "PluginTestSupport.h"

#include <gtest/gtest.h>

#include <cstring>

using namespace ictus;
using namespace ictus::test;

namespace
{
/** The transport of a playing block at `ppq` and `bpm` in numerator / denominator. */
HostPosition transport (double ppq, double bpm, int numerator = 4, int denominator = 4)
{
    HostPosition p;
    p.sampleRate = 48000.0;
    p.hasPpq = p.hasBpm = p.hasTimeSignature = p.playing = true;
    p.ppq = ppq;
    p.bpm = bpm;
    p.timeSigNumerator = numerator;
    p.timeSigDenominator = denominator;
    return p;
}

/** Files blocks of 512 samples at 48 kHz over [from, to) seconds at a steady tempo, starting at ppq `atFrom`;
    the bar start is given when barStart is not negative. */
void fileSteady (HostTempoMap& map, double from, double to, double atFrom, double bpm, int numerator = 4,
                 int denominator = 4, double barStart = -1.0)
{
    const double block = 512.0 / 48000.0;
    for (double t = from; t < to - 1.0e-9; t += block)
    {
        auto p = transport (atFrom + (t - from) * bpm / 60.0, bpm, numerator, denominator);
        p.hasBarStart = barStart >= 0.0;
        p.barStartPpq = std::max (0.0, barStart);
        map.add (t, block, p);
    }
}
} // namespace

TEST (HostTempoMap, ASteadyTempoIsOnePointWhoseBeatsCountTheBar)
{
    HostTempoMap map;
    fileSteady (map, 0.0, 4.0, 0.0, 120.0);
    EXPECT_EQ (map.size(), 1) << "blocks that follow from the one before add nothing";
    const auto grid = map.beats (0.0, 4.0);
    ASSERT_EQ (grid.seconds.size(), 8u);
    ASSERT_TRUE (grid.hasBars());
    for (std::size_t i = 0; i < 8; ++i)
    {
        EXPECT_NEAR (grid.seconds[i], 0.5 * double (i), 1.0e-9);
        EXPECT_EQ (grid.indexInBar[i], int (i % 4));
        EXPECT_EQ (grid.beatsPerBar[i], 4);
    }
}

TEST (HostTempoMap, TempoAndMetreChangesStartNewPoints)
{
    HostTempoMap map;
    fileSteady (map, 0.0, 2.0, 0.0, 120.0); // two bars of 4/4: PPQ 0..4
    fileSteady (map, 2.0, 5.0, 4.0, 60.0, 6, 8,
                4.0); // then 6/8 from PPQ 4 at 60 quarters a minute: eighths every 0.5 s
    EXPECT_EQ (map.size(), 2);
    const auto grid = map.beats (1.0, 4.0);
    const std::vector<double> expected { 1.0, 1.5, 2.0, 2.5, 3.0, 3.5 };
    ASSERT_EQ (grid.seconds.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_NEAR (grid.seconds[i], expected[i], 1.0e-9);
    EXPECT_EQ (grid.indexInBar, (std::vector<int> { 2, 3, 0, 1, 2, 3 }));
    EXPECT_EQ (grid.beatsPerBar, (std::vector<int> { 4, 4, 6, 6, 6, 6 }));
}

TEST (HostTempoMap, TheHostsBarStartPlacesTheDownbeats)
{
    HostTempoMap map;
    auto p = transport (0.0, 120.0, 3, 4);
    p.hasBarStart = true;
    p.barStartPpq = -1.0; // a pickup: the next bar starts at PPQ 2 (1 s), not at PPQ 0
    map.add (0.0, 3.0, p);
    const auto grid = map.beats (0.0, 3.0);
    EXPECT_EQ (grid.indexInBar, (std::vector<int> { 1, 2, 0, 1, 2, 0 }));
}

TEST (HostTempoMap, RefilingASpanReplacesWhatWasThereAndNoTempoGivesNoBeats)
{
    HostTempoMap map;
    fileSteady (map, 0.0, 4.0, 0.0, 120.0);
    fileSteady (map, 2.0, 4.0, 4.0, 90.0);
    const auto grid = map.beats (2.0, 4.0);
    ASSERT_EQ (grid.seconds.size(), 3u);
    EXPECT_NEAR (grid.seconds[1] - grid.seconds[0], 60.0 / 90.0, 1.0e-9) << "the second take's tempo";
    HostTempoMap none;
    auto p = transport (0.0, 120.0);
    p.hasBpm = false;
    none.add (0.0, 1.0, p);
    EXPECT_TRUE (none.beats (0.0, 10.0).seconds.empty());
}

TEST (HostTempoMap, TheCaptureTimelineKeepsThePlayingHostsBeats)
{
    FakePlayHead head; // 120 bpm 4/4, PPQ 0 at sample 0
    auto p = playedProcessor (head, 3.0);
    p->writer().drain();
    const auto grid = p->timeline().hostBeats (0.0, 3.0);
    ASSERT_EQ (grid.seconds.size(), 6u);
    EXPECT_NEAR (grid.seconds[3], 1.5, 1.0e-6);
    EXPECT_EQ (grid.indexInBar[3], 3);
    p->timeline().clear();
    EXPECT_TRUE (p->timeline().hostBeats (0.0, 3.0).seconds.empty());
}

namespace
{
/** A generator that notes the host beats and the setting it was given. */
class BeatNotingGenerator : public ProceduralGenerator
{
public:
    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override
    {
        hostTempo = settings.hostTempo;
        beats = int (audio.hostBeats (0.0, double (audio.end) / CaptureTimeline::rate).seconds.size());
        return ProceduralGenerator::extend (sofar, audio, targetFrames, settings, progress, cancel);
    }
    std::atomic<bool> hostTempo { false };
    std::atomic<int> beats { -1 };
};
} // namespace

TEST (HostTempoMap, TheWorkerHandsTheHostBeatsAndTheSettingToTheGenerator)
{
    auto generator = std::make_unique<BeatNotingGenerator>();
    auto* noted = generator.get();
    IctusProcessor p ({}, std::move (generator));
    EXPECT_FALSE (p.settings().hostTempo) << "off by default: the model finds the beats";
    p.parameters().getParameter ("hostTempo")->setValueNotifyingHost (1.0f);
    EXPECT_TRUE (p.settings().hostTempo);
    FakePlayHead head;
    p.setPlayHead (&head);
    p.setRateAndBufferSizeDetails (44100, 512);
    p.prepareToPlay (44100, 512);
    play (p, &head, 44100, 512, 0, 2.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p.worker().motion()->frames >= 59 && noted->beats >= 0; }));
    EXPECT_TRUE (noted->hostTempo.load());
    EXPECT_GE (noted->beats.load(), 3) << "beats every half second of the captured two";
}

TEST (HostTempoMap, ARestoredProjectFollowsTheHostsBeatsWithoutPlayingAgain)
{
    const auto dir = juce::File (tempDir ("plugin-tempo-cache"));
    ScopedEnvironment cacheDir ("ICTUS_CACHE_DIR", dir.getFullPathName());
    juce::MemoryBlock saved;
    BeatGrid played;
    {
        FakePlayHead head; // 120 bpm 4/4
        auto a = playedProcessor (head, 3.0);
        a->writer().drain();
        played = a->timeline().hostBeats (0.0, 3.0);
        a->getStateInformation (saved);
        a->setPlayHead (nullptr);
    } // the destructor writes the cache
    auto b = makeProcessor();
    b->setStateInformation (saved.getData(), int (saved.getSize()));
    const auto restored = b->timeline().hostBeats (0.0, 3.0);
    ASSERT_EQ (played.seconds.size(), 6u);
    EXPECT_EQ (restored.seconds, played.seconds);
    EXPECT_EQ (restored.indexInBar, played.indexInBar);
    EXPECT_EQ (restored.beatsPerBar, played.beatsPerBar);
}

TEST (HostTempoMap, ACacheWithoutATempoMapOrWithANonsenseOneKeepsItsAudioAndATruncatedOneIsRefused)
{
    FakePlayHead head;
    auto p = playedProcessor (head, 1.0);
    p->writer().drain();
    const juce::File file (tempDir ("plugin-tempo-trailer") + "/capture.bin");
    ASSERT_TRUE (p->timeline().save (file));
    juce::MemoryBlock bytes;
    ASSERT_TRUE (file.loadFileAsData (bytes));
    const std::size_t audioBytes = 16 + 4 * CaptureTimeline::rate + (CaptureTimeline::rate / CaptureTimeline::hop + 1);
    ASSERT_GT (bytes.getSize(), audioBytes + 8) << "a tempo map follows the audio";
    const juce::File old (file.getSiblingFile ("old.bin")), cut (file.getSiblingFile ("cut.bin"));
    ASSERT_TRUE (old.replaceWithData (bytes.getData(), audioBytes));
    ASSERT_TRUE (cut.replaceWithData (bytes.getData(), bytes.getSize() - 8));
    CaptureTimeline a, b;
    EXPECT_TRUE (a.load (old)) << "a cache written before the tempo map was kept";
    EXPECT_EQ (a.end(), CaptureTimeline::rate);
    EXPECT_TRUE (a.hostBeats (0.0, 1.0).seconds.empty());
    EXPECT_FALSE (b.load (cut)) << "a truncated tempo map";
    EXPECT_EQ (b.end(), 0);
    const double noTempo = 0.0; // the first point's bpm: after the count, its seconds and its ppq
    std::memcpy (static_cast<char*> (bytes.getData()) + audioBytes + 8 + 2 * 8, &noTempo, sizeof (noTempo));
    const juce::File nonsense (file.getSiblingFile ("nonsense.bin"));
    ASSERT_TRUE (nonsense.replaceWithData (bytes.getData(), bytes.getSize()));
    EXPECT_TRUE (b.load (nonsense)) << "a tempo map that makes no sense costs the beats, not the audio";
    EXPECT_EQ (b.end(), CaptureTimeline::rate);
    EXPECT_TRUE (b.hostBeats (0.0, 1.0).seconds.empty());
}

TEST (HostTempoMap, RestoreRefusesNumbersThatAreNoTempoMap)
{
    HostTempoMap map;
    fileSteady (map, 0.0, 2.0, 0.0, 120.0);
    fileSteady (map, 2.0, 4.0, 4.0, 90.0, 3, 4);
    const auto numbers = map.serialized();
    ASSERT_EQ (numbers.size(), 12u);
    HostTempoMap copy;
    EXPECT_TRUE (copy.restore (numbers));
    EXPECT_EQ (copy.beats (0.0, 4.0).seconds, map.beats (0.0, 4.0).seconds);
    for (const auto& [index, bad] :
         std::vector<std::pair<int, double>> { { 2, 0.0 }, { 4, 2.5 }, { 5, NAN }, { 6, -1.0 } })
    {
        auto broken = numbers;
        broken[std::size_t (index)] = bad; // no tempo, a fractional metre, NaN, a point before the one before
        EXPECT_FALSE (copy.restore (broken)) << "number " << index;
        EXPECT_EQ (copy.size(), 2);
    }
    EXPECT_FALSE (copy.restore ({ 1.0, 2.0, 3.0 }));
}
