// The editor's timeline strip: the captured audio's waveform overview, the beats followed, what is generated and
// what is pending, the playhead, and clicking on it to seek in the Standalone.

#include "PluginEditor.h"
#include "PluginTestSupport.h"

#include <gtest/gtest.h>

using namespace ictus;
using namespace ictus::test;

namespace
{
/** Paints the strip into an image of its size. */
juce::Image painted (TimelineStrip& strip)
{
    juce::Image image (juce::Image::RGB, strip.getWidth(), strip.getHeight(), true);
    juce::Graphics g (image);
    strip.paint (g);
    return image;
}

/** Plays `seconds` of silence from host second `from` (a playing transport: the silence is filed). */
void playSilence (IctusProcessor& p, FakePlayHead& head, double from, double seconds)
{
    juce::AudioBuffer<float> buffer (2, 512);
    juce::MidiBuffer midi;
    for (juce::int64 done = 0; done < juce::int64 (seconds * 44100); done += 512)
    {
        buffer.clear();
        head.playAt (juce::int64 (from * 44100) + done, 44100);
        p.processBlock (buffer, midi);
    }
}

/** The lowest and highest captured sample in [from, to) seconds, read sample by sample. */
std::pair<float, float> range (const CaptureTimeline& t, double from, double to)
{
    const auto samples =
        t.copy (std::int64_t (from * CaptureTimeline::rate), std::int64_t ((to - from) * CaptureTimeline::rate));
    const auto [low, high] = std::minmax_element (samples.begin(), samples.end());
    return { std::min (0.0f, *low), std::max (0.0f, *high) };
}

/** A mouse click on a component at x (its vertical middle). */
juce::MouseEvent clickAt (juce::Component& c, float x)
{
    const juce::Point<float> at (x, 0.5f * (float) c.getHeight());
    return juce::MouseEvent (juce::Desktop::getInstance().getMainMouseSource(), at, {}, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f,
                             &c, &c, juce::Time::getCurrentTime(), at, juce::Time::getCurrentTime(), 1, false);
}
} // namespace

TEST (Timeline, DrawsTheBeatsDownbeatsTallWhatIsGeneratedWhatIsPendingAndThePlayhead)
{
    CaptureTimeline silence;
    TimelineStrip strip;
    strip.setSize (200, 30);
    auto grid = std::make_shared<const BeatGrid> (BeatGrid { { 1.0, 3.0, 5.0, 7.0 }, { 0, 1, 0, 1 }, { 2, 2, 2, 2 } });
    strip.update (silence, { grid, 8.0, 4.0, 6.0, 2.0 });
    const auto image = painted (strip);
    const auto background = TimelineStrip::backgroundColour();
    const int down = int (TimelineStrip::xOf (1.0, 8.0, 200)), up = int (TimelineStrip::xOf (3.0, 8.0, 200));
    const int bar = 30 - TimelineStrip::barHeight (30) / 2;
    EXPECT_EQ (image.getPixelAt (down, 0), TimelineStrip::downbeatColour()) << "a downbeat reaches the top";
    EXPECT_EQ (image.getPixelAt (up, 0), background) << "another beat is shorter";
    EXPECT_EQ (image.getPixelAt (up, 20), juce::Colours::lightgrey);
    EXPECT_EQ (image.getPixelAt (int (TimelineStrip::xOf (2.0, 8.0, 200)), 2), juce::Colours::white) << "the playhead";
    EXPECT_EQ (image.getPixelAt (int (TimelineStrip::xOf (3.5, 8.0, 200)), bar), TimelineStrip::generatedColour())
        << "generated up to 4 s";
    EXPECT_EQ (image.getPixelAt (int (TimelineStrip::xOf (5.5, 8.0, 200)), bar), TimelineStrip::pendingColour())
        << "pending from 4 s to 6 s";
    EXPECT_EQ (image.getPixelAt (int (TimelineStrip::xOf (6.5, 8.0, 200)), bar), background)
        << "nothing captured after 6 s";
}

TEST (Timeline, MotionMadeLiveThatIsRefinedWhenTheHostStopsIsDrawnLighter)
{
    CaptureTimeline silence;
    TimelineStrip strip;
    strip.setSize (200, 30);
    TimelineState state { std::make_shared<const BeatGrid>(), 8.0, 6.0, 6.0, -1.0 };
    state.draftSeconds = 4.0;
    strip.update (silence, state);
    const auto image = painted (strip);
    const int bar = 30 - TimelineStrip::barHeight (30) / 2;
    EXPECT_EQ (image.getPixelAt (int (TimelineStrip::xOf (3.5, 8.0, 200)), bar), TimelineStrip::generatedColour());
    EXPECT_EQ (image.getPixelAt (int (TimelineStrip::xOf (4.5, 8.0, 200)), bar), TimelineStrip::draftColour())
        << "made live from 4 s";
    state.draftSeconds = -1.0; // refined
    strip.update (silence, state);
    EXPECT_EQ (painted (strip).getPixelAt (int (TimelineStrip::xOf (4.5, 8.0, 200)), bar),
               TimelineStrip::generatedColour());
}

TEST (Timeline, TheWaveformOverviewIsTheCapturedAudiosEnvelopeAndFollowsARecapture)
{
    FakePlayHead head;
    auto p = playedProcessor (head, 2.0);
    ASSERT_TRUE (waitFor ([&] { return p->timeline().end() >= 2 * CaptureTimeline::rate - 512; }));
    std::vector<float> lows (4), highs;
    p->timeline().overview (0.0, 4.0, lows, highs);
    for (int b = 0; b < 4; ++b)
    {
        const auto [low, high] = range (p->timeline(), b, b + 1.0);
        EXPECT_NEAR (lows[size_t (b)], low, 1.0e-6) << "second " << b;
        EXPECT_NEAR (highs[size_t (b)], high, 1.0e-6) << "second " << b;
    }
    EXPECT_GT (highs[0], 0.3f) << "the tone is there";
    EXPECT_EQ (highs[3], 0.0f) << "nothing captured after 2 s";
    playSilence (*p, head, 0.0, 1.0);
    ASSERT_TRUE (waitFor ([&] { return range (p->timeline(), 0.1, 0.9).second == 0.0f; }));
    p->timeline().overview (0.1, 0.9, lows, highs);
    EXPECT_LT (highs[1], 0.01f) << "the silence played over the tone replaced its envelope";
    p->setPlayHead (nullptr);
}

TEST (Timeline, TheStripDrawsTheWaveformOnlyWhereAudioWasCaptured)
{
    FakePlayHead head;
    auto p = playedProcessor (head, 2.0);
    ASSERT_TRUE (waitFor ([&] { return p->timeline().end() >= 2 * CaptureTimeline::rate - 512; }));
    TimelineStrip strip;
    strip.setSize (400, 40);
    strip.update (p->timeline(), { nullptr, 4.0, 0.0, 2.0, -1.0 });
    const auto image = painted (strip);
    int waveform = 0, beyond = 0;
    for (int y = 0; y < 40 - TimelineStrip::barHeight (40); ++y)
        for (int x = 0; x < 400; ++x)
        {
            waveform += x < 190 && image.getPixelAt (x, y) == TimelineStrip::waveformColour() ? 1 : 0;
            beyond += x >= 210 && image.getPixelAt (x, y) != TimelineStrip::backgroundColour() ? 1 : 0;
        }
    EXPECT_GT (waveform, 190 * 10) << "the tone's envelope fills the first half";
    EXPECT_EQ (beyond, 0) << "nothing drawn after the captured audio";
    p->setPlayHead (nullptr);
}

TEST (Timeline, ClickingItSeeksTheStandalonesPlayerAndTheViewShowsThatMoment)
{
    auto p = makeProcessor();
    const auto file = juce::File (tempDir ("timeline-seek")).getChildFile ("four.wav");
    writeTestWav (file, 4.0);
    ASSERT_TRUE (p->player().load (file, 44100.0).isEmpty());
    IctusEditor editor (*p, true);
    editor.refresh();
    auto& strip = editor.timelineStrip();
    strip.mouseDown (clickAt (strip, 0.25f * (float) strip.getWidth()));
    const double secondsPerPixel = 4.0 / strip.getWidth();
    EXPECT_NEAR (p->player().positionSeconds(), 1.0, secondsPerPixel);
    EXPECT_NEAR (editor.currentFrame().frame, 30.0 * p->player().positionSeconds(), 1.0e-6)
        << "paused: the view shows where it will play on from";
    IctusEditor plugin (*p, false);
    plugin.refresh();
    plugin.timelineStrip().mouseDown (
        clickAt (plugin.timelineStrip(), 0.75f * (float) plugin.timelineStrip().getWidth()));
    EXPECT_NEAR (p->player().positionSeconds(), 1.0, secondsPerPixel) << "in a host the host's transport decides";
}
