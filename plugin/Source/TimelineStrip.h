#pragma once

#include "CaptureTimeline.h"
#include "ictus/Types.h"

#include <juce_gui_basics/juce_gui_basics.h>

#include <functional>
#include <memory>

namespace ictus
{

/** What the timeline shows besides the audio, over [0, span) seconds of the host timeline. */
struct TimelineState
{
    std::shared_ptr<const BeatGrid> beats; ///< the beats the motion follows (may be null)
    double spanSeconds = 0.0;      ///< the strip's length: the captured audio (the Standalone's file when longer)
    double generatedSeconds = 0.0; ///< motion exists up to here
    double capturedSeconds = 0.0;  ///< audio captured up to here: [generated, captured) is still pending
    double positionSeconds = -1.0; ///< the playhead (negative: none)
    double draftSeconds = -1.0;    ///< [draft, generated) was made live and is refined once the host stops (negative:
                                   ///< none)

    /** Whether two states draw the same. */
    bool operator== (const TimelineState& o) const
    {
        return beats == o.beats && spanSeconds == o.spanSeconds && generatedSeconds == o.generatedSeconds
               && capturedSeconds == o.capturedSeconds && positionSeconds == o.positionSeconds
               && draftSeconds == o.draftSeconds;
    }
};

/** The timeline under the conductor: the captured audio's waveform overview, the beats the motion follows (a tick
    each, downbeats tall and red), a bar of what is generated and what is still pending, and the playhead.
    Clicking or dragging on it asks to seek (onSeek; the Standalone's player). */
class TimelineStrip : public juce::Component, public juce::SettableTooltipClient
{
public:
    /** An empty, opaque strip. */
    TimelineStrip();

    /** Shows a new state; the waveform is read again from the audio (its kept envelope) when the audio or the span
        changed, at most 10 times a second, or at once when the strip's width changed. Repaints only on a change. */
    void update (const CaptureTimeline& audio, TimelineState state);

    /** What the strip says while no audio has been captured. */
    void setEmptyText (const juce::String& text) { emptyText = text; }

    /** Called with the moment clicked or dragged to, in seconds (null: clicking does nothing). */
    std::function<void (double seconds)> onSeek;

    /** Draws the waveform, the generated and pending bar, the beats and the playhead. */
    void paint (juce::Graphics& g) override;

    /** Seeks to the moment under the mouse. */
    void mouseDown (const juce::MouseEvent& e) override;

    /** Seeks to the moment under the mouse while dragging. */
    void mouseDrag (const juce::MouseEvent& e) override { mouseDown (e); }

    /** The x of a moment in a strip `width` pixels wide that shows spanSeconds. */
    static float xOf (double seconds, double spanSeconds, int width);

    /** The height of the generated / pending bar along the bottom. */
    static int barHeight (int stripHeight) { return juce::jlimit (3, 6, stripHeight / 6); }

    /** The colour of a downbeat's tick (an ordinary beat's is light grey). */
    static juce::Colour downbeatColour() { return juce::Colour (255, 41, 51); }

    /** The colour of the part of the bar that is generated. */
    static juce::Colour generatedColour() { return juce::Colour (0, 128, 255); }

    /** The colour of the generated part that is refined once the host stops (a lighter generatedColour). */
    static juce::Colour draftColour() { return juce::Colour (128, 191, 255); }

    /** The colour of the part of the bar still pending (captured, no motion yet). */
    static juce::Colour pendingColour() { return juce::Colour (255, 176, 32); }

    /** The waveform's colour. */
    static juce::Colour waveformColour() { return juce::Colour (0xff7d8794); }

    /** The background's colour. */
    static juce::Colour backgroundColour() { return juce::Colour (0xff20242a); }

private:
    void readWaveform (const CaptureTimeline& audio);
    void paintWaveform (juce::Graphics& g, juce::Rectangle<float> area) const;
    void paintBeats (juce::Graphics& g, float height) const;
    void paintProgress (juce::Graphics& g, juce::Rectangle<float> bar) const;

    TimelineState shown;
    std::vector<float> lows, highs;
    float gain = 1.0f; // the loudest bucket drawn full height (up to 40 dB louder): a quiet recording is still seen
    juce::String emptyText;
    std::uint64_t readRevision = 0;
    double readSpan = -1.0, readAtMs = 0.0;
};

} // namespace ictus
