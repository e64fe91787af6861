#pragma once

#include "ictus/Types.h"

#include <juce_gui_basics/juce_gui_basics.h>

#include <memory>

namespace ictus
{

/** What the view shows at one moment: a frame of the motion (the rest pose before there is any) and the beat flash. */
struct ViewFrame
{
    std::shared_ptr<const Motion> motion;
    double frame = 0.0;     ///< fractional motion frame
    double beatFlash = 0.0; ///< 0..1
    bool resting = false;   ///< the motion is the rest pose: nothing has been generated yet
    juce::String elapsed;   ///< "m:ss.d" or empty
};

/** The conductor drawn with the exporters' painter (Cairo, into the image's pixels), at the display's pixel
    density (the host's scale factor included). */
class ConductorView : public juce::Component
{
public:
    ConductorView();

    /** Shows a new moment (repaints). */
    void show (ViewFrame frame);

    /** Draws the figure, rendered at the context's physical pixel scale. */
    void paint (juce::Graphics& g) override;

    /** The size in pixels of the image the last paint rendered (the component's size times the pixel scale). */
    juce::Point<int> renderedSize() const { return { canvas.getWidth(), canvas.getHeight() }; }

    /** Draws the figure for a moment into an ARGB image of any size (also used by the benchmark). */
    static void renderFigure (juce::Image& image, const ViewFrame& frame);

private:
    ViewFrame current;
    juce::Image canvas;
};

} // namespace ictus
