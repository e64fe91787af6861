#include "ConductorView.h"

#if ICTUS_HAVE_EXPORTERS
 #include "ConductorPainter.h"
#endif

namespace ictus
{

ConductorView::ConductorView()
{
    setOpaque (true);
}

void ConductorView::show (ViewFrame frame)
{
    current = std::move (frame);
    repaint();
}

[[maybe_unused]] static void drawFallback (juce::Image& image, const Motion& m, int f)
{
    static const int bones[][2] = { { 5, 6 }, { 5, 7 }, { 7, 9 }, { 6, 8 }, { 8, 10 }, { 5, 11 }, { 6, 12 }, { 11, 12 }, { 0, 5 }, { 0, 6 } };
    juce::Graphics g (image);
    g.fillAll (juce::Colours::white);
    const float size = (float) juce::jmin (image.getWidth(), image.getHeight());
    const float ox = 0.5f * ((float) image.getWidth() - size), oy = 0.5f * ((float) image.getHeight() - size);
    auto at = [&] (int j) { return juce::Point<float> (ox + m.x (f, j) * size, oy + m.y (f, j) * size); };
    g.setColour (juce::Colour (0, 128, 255));
    for (auto& b : bones)
        g.drawLine (juce::Line<float> (at (b[0]), at (b[1])), size * 0.02f);
    g.setColour (juce::Colour (255, 41, 51));
    for (int j : { 9, 10 })
        g.fillEllipse (juce::Rectangle<float> (size * 0.03f, size * 0.03f).withCentre (at (j)));
}

void ConductorView::renderFigure (juce::Image& image, const ViewFrame& frame)
{
    if (frame.motion == nullptr || frame.motion->frames == 0)
    {
        image.clear (image.getBounds(), juce::Colours::white);
        return;
    }
    const double f = juce::jlimit (0.0, double (frame.motion->frames - 1), frame.frame);
#if ICTUS_HAVE_EXPORTERS
    PainterOverlay overlay;
    overlay.beatFlash = frame.beatFlash;
    overlay.elapsed = frame.elapsed.toStdString();
    juce::Image::BitmapData pixels (image, juce::Image::BitmapData::readWrite);
    ConductorPainter().paint (pixels.data, image.getWidth(), image.getHeight(), pixels.lineStride, *frame.motion, f, overlay);
#else
    drawFallback (image, *frame.motion, int (f));
#endif
}

void ConductorView::paint (juce::Graphics& g)
{
    auto area = getLocalBounds();
    const auto strip = area.removeFromBottom (juce::jmin (24, area.getHeight() / 5));
    if (area.getWidth() > 0 && area.getHeight() > 0)
    {
        if (canvas.getWidth() != area.getWidth() || canvas.getHeight() != area.getHeight())
            canvas = juce::Image (juce::Image::ARGB, area.getWidth(), area.getHeight(), true, juce::SoftwareImageType());
        renderFigure (canvas, current);
        g.drawImageAt (canvas, area.getX(), area.getY());
    }
    paintBeats (g, strip);
}

void ConductorView::paintBeats (juce::Graphics& g, juce::Rectangle<int> area) const
{
    g.setColour (juce::Colour (0xff20242a));
    g.fillRect (area);
    const float centre = (float) area.getCentreX();
    const float pixelsPerSecond = (float) area.getWidth() / 4.0f; // two seconds either side of now
    for (size_t i = 0; i < current.beatOffsets.size(); ++i)
    {
        const float x = centre + (float) current.beatOffsets[i] * pixelsPerSecond;
        const bool down = i < current.downbeats.size() && current.downbeats[i];
        g.setColour (down ? juce::Colour (255, 41, 51) : juce::Colours::lightgrey);
        g.fillRect (juce::Rectangle<float> (x - 1.5f, (float) area.getY() + (down ? 2.0f : 6.0f), 3.0f, (float) area.getHeight() - (down ? 4.0f : 12.0f)));
    }
    g.setColour (juce::Colours::white);
    g.drawVerticalLine (juce::roundToInt (centre), (float) area.getY(), (float) area.getBottom());
}

} // namespace ictus
