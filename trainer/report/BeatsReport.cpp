#include "report/BeatsReport.h"
#include "report/HtmlReport.h"

#include "core/AtomicFile.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ictus::cli
{

namespace
{
constexpr double pixelsPerSecond = 40, waveHeight = 120, tempoHeight = 90, left = 50;

/** The waveform's peak envelope, one column per pixel, as an SVG polygon mirrored about the middle. */
std::string envelope (const std::vector<float>& samples, int sampleRate, double seconds, double start)
{
    const int columns = std::max (1, int (std::ceil (seconds * pixelsPerSecond)));
    float loudest = 1e-6f;
    for (float s : samples)
        loudest = std::max (loudest, std::abs (s));
    std::vector<float> peak (std::size_t (columns), 0.0f);
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
        const auto c = std::min<std::size_t> (peak.size() - 1, std::size_t (double (i) / sampleRate * pixelsPerSecond));
        peak[c] = std::max (peak[c], std::abs (samples[i]) / loudest);
    }
    std::ostringstream top;
    for (int c = 0; c < columns; ++c)
    {
        const double x = left + (start * pixelsPerSecond) + c, h = 0.5 * waveHeight * peak[std::size_t (c)];
        top << x << ',' << 0.5 * waveHeight - h << ' ';
    }
    for (int c = columns - 1; c >= 0; --c)
        top << left + (start * pixelsPerSecond) + c << ','
            << 0.5 * waveHeight + 0.5 * waveHeight * peak[std::size_t (c)] << ' ';
    return "<polygon fill=\"#9ab\" points=\"" + top.str() + "\"/>";
}

/** Beat lines over the waveform and the tempo between beats as a stepped line below it (40-220 BPM). */
std::string beats (const BeatGrid& g)
{
    std::ostringstream svg;
    int bar = 0;
    for (std::size_t i = 0; i < g.seconds.size(); ++i)
    {
        const double x = left + g.seconds[i] * pixelsPerSecond;
        const bool down = g.hasBars() && g.indexInBar[i] == 0;
        bar += down ? 1 : 0;
        svg << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"0\" y2=\"" << waveHeight << "\" stroke=\""
            << (down ? "#222" : "#d0342c") << "\" stroke-width=\"" << (down ? 1.6 : 0.8) << "\"/>";
        if (down)
            svg << "<text x=\"" << x + 2 << "\" y=\"11\" font-size=\"10\">" << bar << "</text>";
    }
    auto y = [] (double bpm)
    { return waveHeight + 10 + tempoHeight * (1 - (std::clamp (bpm, 40.0, 220.0) - 40) / 180); };
    svg << "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"";
    for (std::size_t i = 0; i + 1 < g.seconds.size(); ++i)
    {
        const double bpm = 60 / (g.seconds[i + 1] - g.seconds[i]);
        svg << left + g.seconds[i] * pixelsPerSecond << ',' << y (bpm) << ' '
            << left + g.seconds[i + 1] * pixelsPerSecond << ',' << y (bpm) << ' ';
    }
    svg << "\"/>";
    for (double bpm : { 60.0, 120.0, 180.0 })
        svg << "<text x=\"4\" y=\"" << y (bpm) + 4 << "\" font-size=\"10\" fill=\"#1f77b4\">" << bpm << "</text>"
            << "<line x1=\"" << left << "\" x2=\"100000\" y1=\"" << y (bpm) << "\" y2=\"" << y (bpm)
            << "\" stroke=\"#ddd\"/>";
    return svg.str();
}
} // namespace

void writeBeatsPage (const std::string& path, const std::string& title, const std::vector<float>& samples,
                     int sampleRate, double start, const BeatGrid& grid)
{
    const double seconds = double (samples.size()) / sampleRate;
    const double width = left + (start + seconds) * pixelsPerSecond + 20, height = waveHeight + tempoHeight + 40;
    std::ostringstream h;
    h << "<!doctype html><meta charset=\"utf-8\"><title>Beats of " << escapeHtml (title) << "</title>"
      << "<style>body{font-family:sans-serif;margin:1em}div{overflow-x:auto}</style>"
      << "<h1>Beats of " << escapeHtml (title) << "</h1><p>" << grid.seconds.size() << " beats";
    if (grid.hasBars())
        h << " in " << std::count (grid.indexInBar.begin(), grid.indexInBar.end(), 0)
          << " bars (dark lines: downbeats, numbered)";
    h << "; below, the tempo between beats (beats per minute). The same beats are in the .beats.txt, .labels.txt "
         "(Audacity)"
      << " and .tempo.mid (a tempo map for a DAW) beside this page.</p><div><svg xmlns=\"http://www.w3.org/2000/svg\" "
         "width=\""
      << width << "\" height=\"" << height << "\">" << envelope (samples, sampleRate, seconds, start) << beats (grid);
    for (int s = int (std::ceil (start)); s <= int (start + seconds); s += 5)
        h << "<text x=\"" << left + s * pixelsPerSecond << "\" y=\"" << height - 4 << "\" font-size=\"10\">" << s
          << " s</text>";
    h << "</svg></div>";
    writeTextAtomically (path, h.str());
}

} // namespace ictus::cli
