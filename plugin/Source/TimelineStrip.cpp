#include "TimelineStrip.h"

namespace ictus
{

TimelineStrip::TimelineStrip()
{
    setOpaque (true);
}

void TimelineStrip::update (const CaptureTimeline& audio, TimelineState state)
{
    const double now = juce::Time::getMillisecondCounterHiRes();
    const auto revision = audio.revision();
    const bool resized = lows.size() != std::size_t (juce::jmax (0, getWidth()));
    const bool changed = (revision != readRevision || state.spanSeconds != readSpan)
                         && now - readAtMs >= 100.0; // the span grows as audio comes
    if (resized || changed)
    {
        readRevision = revision;
        readSpan = state.spanSeconds; // until the next read the waveform keeps this span's scale
        readAtMs = now;
        readWaveform (audio);
    }
    if (state == shown && ! resized && ! changed)
        return;
    shown = std::move (state);
    repaint();
}

void TimelineStrip::readWaveform (const CaptureTimeline& audio)
{
    lows.resize (std::size_t (juce::jmax (0, getWidth())));
    audio.overview (0.0, readSpan, lows, highs);
    float peak = 0.01f;
    for (std::size_t x = 0; x < lows.size(); ++x)
        peak = juce::jmax (peak, highs[x], -lows[x]);
    gain = 1.0f / peak;
}

float TimelineStrip::xOf (double seconds, double spanSeconds, int width)
{
    return spanSeconds > 0.0 ? float (seconds / spanSeconds * width) : 0.0f;
}

void TimelineStrip::mouseDown (const juce::MouseEvent& e)
{
    if (onSeek && shown.spanSeconds > 0.0 && getWidth() > 0)
        onSeek (juce::jlimit (0.0, shown.spanSeconds, double (e.position.x) / getWidth() * shown.spanSeconds));
}

void TimelineStrip::paint (juce::Graphics& g)
{
    g.fillAll (backgroundColour());
    if (shown.spanSeconds <= 0.0)
    {
        g.setColour (waveformColour());
        g.setFont (juce::jmin (14.0f, 0.45f * (float) getHeight()));
        g.drawFittedText (emptyText, getLocalBounds().reduced (6, 0), juce::Justification::centred, 1);
        return;
    }
    auto area = getLocalBounds().toFloat();
    const auto bar = area.removeFromBottom ((float) barHeight (getHeight()));
    paintWaveform (g, area.reduced (0.0f, 1.0f));
    paintProgress (g, bar);
    paintBeats (g, area.getHeight());
    if (shown.positionSeconds >= 0.0 && shown.spanSeconds > 0.0)
    {
        g.setColour (juce::Colours::white);
        g.fillRect (juce::Rectangle<float> (xOf (shown.positionSeconds, shown.spanSeconds, getWidth()) - 0.5f, 0.0f,
                                            2.0f, (float) getHeight()));
    }
}

void TimelineStrip::paintWaveform (juce::Graphics& g, juce::Rectangle<float> area) const
{
    g.setColour (waveformColour());
    const float centre = area.getCentreY(), half = 0.5f * area.getHeight();
    for (std::size_t x = 0; x < lows.size() && x < highs.size(); ++x)
    {
        const float top = centre - juce::jmin (1.0f, highs[x] * gain) * half,
                    bottom = centre - juce::jmax (-1.0f, lows[x] * gain) * half;
        if (bottom - top >= 0.5f)
            g.fillRect (juce::Rectangle<float> ((float) x, top, 1.0f, bottom - top));
    }
}

void TimelineStrip::paintProgress (juce::Graphics& g, juce::Rectangle<float> bar) const
{
    if (shown.spanSeconds <= 0.0)
        return;
    const int w = getWidth();
    const float generated = xOf (juce::jmin (shown.generatedSeconds, shown.spanSeconds), shown.spanSeconds, w);
    const float captured = xOf (juce::jmin (shown.capturedSeconds, shown.spanSeconds), shown.spanSeconds, w);
    g.setColour (generatedColour());
    g.fillRect (bar.withWidth (generated));
    if (shown.draftSeconds >= 0.0 && shown.draftSeconds < shown.generatedSeconds)
    {
        const float draft = xOf (juce::jmin (shown.draftSeconds, shown.spanSeconds), shown.spanSeconds, w);
        g.setColour (draftColour());
        g.fillRect (bar.withX (draft).withWidth (generated - draft));
    }
    if (captured > generated)
    {
        g.setColour (pendingColour());
        g.fillRect (bar.withX (generated).withWidth (captured - generated));
    }
}

void TimelineStrip::paintBeats (juce::Graphics& g, float height) const
{
    if (shown.beats == nullptr || shown.spanSeconds <= 0.0)
        return;
    const auto& grid = *shown.beats;
    const bool bars = grid.hasBars();
    int lastPixel = -1;
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
    {
        const bool down = bars && grid.indexInBar[i] == 0;
        const float x = xOf (grid.seconds[i], shown.spanSeconds, getWidth());
        if (! down && int (x) == lastPixel)
            continue; // dense beats (a long capture): one tick a pixel
        lastPixel = int (x);
        g.setColour (down ? downbeatColour() : juce::Colours::lightgrey);
        g.fillRect (juce::Rectangle<float> (x, down ? 0.0f : 0.55f * height, 1.0f, down ? height : 0.45f * height));
    }
}

} // namespace ictus
