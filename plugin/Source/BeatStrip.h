#pragma once

#include "core/Types.h"

#include <juce_gui_basics/juce_gui_basics.h>

#include <memory>

namespace ictus
{

/** A thin strip of the beats the model follows across the whole captured span: a tick per beat, downbeats taller
    and red, the playback position as a white line (a stand-in for the full timeline of issue 33). */
class BeatStrip : public juce::Component
{
public:
    /** An empty, opaque strip. */
    BeatStrip();

    /** Shows these beats (may be null) over [0, spanSeconds) with the playback position at positionSeconds
        (negative: none); repaints only when something changed. */
    void show (std::shared_ptr<const BeatGrid> beats, double spanSeconds, double positionSeconds);

    /** Draws the ticks and the position. */
    void paint (juce::Graphics& g) override;

    /** The x of a moment in a strip `width` pixels wide that shows spanSeconds. */
    static float xOf (double seconds, double spanSeconds, int width);

    /** The colour of a downbeat's tick (an ordinary beat's is light grey). */
    static juce::Colour downbeatColour() { return juce::Colour (255, 41, 51); }

private:
    std::shared_ptr<const BeatGrid> grid;
    double span = 0.0, position = -1.0;
};

} // namespace ictus
