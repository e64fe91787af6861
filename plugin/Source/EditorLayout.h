#pragma once

#include <juce_gui_basics/juce_gui_basics.h>

#include <vector>

namespace ictus
{

/** Places items of the given minimum widths in as few rows of rowHeight at the top of `area` as hold them (removing
    those rows from it), the rows balanced so that the longest is as short as it can be, each item widened by an
    equal share of its row's spare room, at most maxExtra. Returns each item's bounds, in order. */
std::vector<juce::Rectangle<int>> flowRows (juce::Rectangle<int>& area, const std::vector<int>& widths, int rowHeight,
                                            int gap, int maxExtra);

/** A parameter's name, its horizontal slider and its number box, laid out so that the slider's track is never
    narrower than minimumTrack. */
class LabelledSlider : public juce::Component
{
public:
    /** The narrowest the slider's track may be. */
    static constexpr int minimumTrack = 100;

    /** The number box's width. */
    static constexpr int numberBoxWidth = 56;

    /** A slider named `name`. */
    explicit LabelledSlider (const juce::String& name);

    /** The narrowest this can be: the name, the minimum track and the number box. */
    int minimumWidth() const;

    /** The width of the slider's track (the slider less its number box). */
    int trackWidth() const { return slider.getWidth() - numberBoxWidth; }

    /** Places the name, then the slider with its number box. */
    void resized() override;

    juce::Slider slider; ///< attached to the parameter by the editor
    juce::Label label;   ///< the parameter's name
};

} // namespace ictus
