#pragma once

#include "core/Types.h"

#include <juce_gui_basics/juce_gui_basics.h>

#include <memory>

namespace ictus
{

/** What the view shows at one moment: a frame of the motion, the beat flash and the beats around it. */
struct ViewFrame
{
    std::shared_ptr<const Motion> motion;
    double frame = 0.0;         ///< fractional motion frame
    double beatFlash = 0.0;     ///< 0..1
    std::vector<double> beatOffsets; ///< beats around now, in seconds relative to now (negative: past)
    std::vector<bool> downbeats;     ///< beside beatOffsets: the bar's first beat
    juce::String elapsed;       ///< "m:ss.d" or empty
};

/** The conductor drawn with the exporters' painter (Cairo, into the image's pixels), with a strip of beat
    markers along the bottom. */
class ConductorView : public juce::Component
{
public:
    ConductorView();

    /** Shows a new moment (repaints). */
    void show (ViewFrame frame);

    void paint (juce::Graphics& g) override;

    /** Draws the figure for a moment into an ARGB image of any size (also used by the benchmark). */
    static void renderFigure (juce::Image& image, const ViewFrame& frame);

private:
    void paintBeats (juce::Graphics& g, juce::Rectangle<int> area) const;

    ViewFrame current;
    juce::Image canvas;
};

} // namespace ictus
