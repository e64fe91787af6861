#include "BeatStrip.h"

namespace ictus
{

BeatStrip::BeatStrip()
{
    setOpaque (true);
}

void BeatStrip::show (std::shared_ptr<const BeatGrid> beats, double spanSeconds, double positionSeconds)
{
    if (beats == grid && spanSeconds == span && positionSeconds == position)
        return;
    grid = std::move (beats);
    span = spanSeconds;
    position = positionSeconds;
    repaint();
}

float BeatStrip::xOf (double seconds, double spanSeconds, int width)
{
    return spanSeconds > 0.0 ? float (seconds / spanSeconds * width) : 0.0f;
}

void BeatStrip::paint (juce::Graphics& g)
{
    g.fillAll (juce::Colour (0xff20242a));
    const int w = getWidth();
    const float h = (float) getHeight();
    if (grid != nullptr && span > 0.0)
    {
        const bool bars = grid->hasBars();
        int lastPixel = -1;
        for (std::size_t i = 0; i < grid->seconds.size(); ++i)
        {
            const bool down = bars && grid->indexInBar[i] == 0;
            const float x = xOf (grid->seconds[i], span, w);
            if (! down && int (x) == lastPixel)
                continue; // dense beats (a long capture): one tick a pixel
            lastPixel = int (x);
            g.setColour (down ? downbeatColour() : juce::Colours::lightgrey);
            g.fillRect (juce::Rectangle<float> (x, down ? 0.0f : 0.45f * h, 1.0f, down ? h : 0.55f * h));
        }
    }
    if (position >= 0.0 && span > 0.0)
    {
        g.setColour (juce::Colours::white);
        g.drawVerticalLine (juce::roundToInt (xOf (position, span, w)), 0.0f, h);
    }
}

} // namespace ictus
