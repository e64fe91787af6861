#include "EditorLayout.h"

namespace ictus
{

/** The row of each item when rows are filled in order up to `limit` pixels. */
static std::vector<int> fillRows (const std::vector<int>& widths, int gap, int limit)
{
    std::vector<int> rows;
    int row = 0, used = 0;
    for (const int w : widths)
    {
        if (used > 0 && used + gap + w > limit)
            ++row, used = 0;
        used += (used > 0 ? gap : 0) + w;
        rows.push_back (row);
    }
    return rows;
}

static int rowCount (const std::vector<int>& rows)
{
    return rows.empty() ? 0 : rows.back() + 1;
}

std::vector<juce::Rectangle<int>> flowRows (juce::Rectangle<int>& area, const std::vector<int>& widths, int rowHeight,
                                            int gap, int maxExtra)
{
    const int available = area.getWidth();
    const int fewest = rowCount (fillRows (widths, gap, available));
    int low = 0, high = available; // the shortest limit that still gives the fewest rows: balanced rows
    for (const int w : widths)
        low = juce::jmax (low, juce::jmin (w, available));
    while (low < high)
    {
        const int mid = (low + high) / 2;
        if (rowCount (fillRows (widths, gap, mid)) <= fewest)
            high = mid;
        else
            low = mid + 1;
    }
    const auto rows = fillRows (widths, gap, high);
    std::vector<juce::Rectangle<int>> bounds (widths.size());
    for (int r = 0; r < rowCount (rows); ++r)
    {
        auto line = area.removeFromTop (rowHeight);
        int used = 0, count = 0;
        for (size_t i = 0; i < widths.size(); ++i)
            if (rows[i] == r)
                used += widths[i] + (count++ > 0 ? gap : 0);
        const int extra = juce::jlimit (0, maxExtra, (available - used) / juce::jmax (1, count));
        for (size_t i = 0; i < widths.size(); ++i)
            if (rows[i] == r)
            {
                bounds[i] = line.removeFromLeft (juce::jmin (line.getWidth(), widths[i] + extra));
                line.removeFromLeft (gap);
            }
    }
    return bounds;
}

LabelledSlider::LabelledSlider (const juce::String& name)
{
    slider.setSliderStyle (juce::Slider::LinearHorizontal);
    slider.setTextBoxStyle (juce::Slider::TextBoxRight, false, numberBoxWidth, 20);
    slider.setColour (juce::Slider::backgroundColourId, juce::Colour (0xff4a525e)); // the track visible on the panel
    label.setText (name, juce::dontSendNotification);
    label.setJustificationType (juce::Justification::centredRight);
    addAndMakeVisible (label);
    addAndMakeVisible (slider);
}

int LabelledSlider::minimumWidth() const
{
    const auto font = label.getFont();
    const int name = juce::roundToInt (font.getStringWidthFloat (label.getText()) + 0.5f)
                     + label.getBorderSize().getLeftAndRight() + 2;
    return name + minimumTrack + numberBoxWidth;
}

void LabelledSlider::resized()
{
    auto area = getLocalBounds();
    label.setBounds (area.removeFromLeft (minimumWidth() - minimumTrack - numberBoxWidth));
    slider.setBounds (area);
}

} // namespace ictus
