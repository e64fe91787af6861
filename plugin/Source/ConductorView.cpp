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
    static const int bones[][2] = { { 5, 6 },  { 5, 7 },  { 7, 9 },   { 6, 8 }, { 8, 10 },
                                    { 5, 11 }, { 6, 12 }, { 11, 12 }, { 0, 5 }, { 0, 6 } };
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
    ConductorPainter().paint (pixels.data, image.getWidth(), image.getHeight(), pixels.lineStride, *frame.motion, f,
                              overlay);
#else
    drawFallback (image, *frame.motion, int (f));
#endif
}

void ConductorView::paint (juce::Graphics& g)
{
    const auto area = getLocalBounds();
    const float scale = juce::jlimit (1.0f, 4.0f, g.getInternalContext().getPhysicalPixelScaleFactor());
    const int w = juce::roundToInt ((float) area.getWidth() * scale),
              h = juce::roundToInt ((float) area.getHeight() * scale);
    if (w <= 0 || h <= 0)
        return;
    if (canvas.getWidth() != w || canvas.getHeight() != h)
        canvas = juce::Image (juce::Image::ARGB, w, h, true, juce::SoftwareImageType());
    renderFigure (canvas, current);
    g.drawImage (canvas, area.toFloat());
}

} // namespace ictus
