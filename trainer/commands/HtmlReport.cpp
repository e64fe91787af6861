#include "commands/HtmlReport.h"
#include "core/AtomicFile.h"
#include "core/Error.h"
#include "metrics/BeatConsistency.h"
#include "metrics/Beats.h"
#include "support/JsonLog.h"

#include <cmath>
#include <sstream>

namespace ictus::cli
{

namespace
{
const char* const palette[] = { "#222", "#888", "#bbb", "#d0342c", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e" };

std::string escape (const std::string& text) { return escapeHtml (text); }

std::string number (double v, int digits = 4)
{
    if (! std::isfinite (v))
        return "&ndash;";
    std::ostringstream s;
    s.precision (digits);
    s << v;
    return s.str();
}

std::string table (const Evaluation& e)
{
    std::ostringstream h;
    h << "<table><tr><th>system</th><th>MSE</th><th>FGD</th><th>BC</th><th>BC motion&rarr;music</th><th>Diversity</th><th>SE (L1)</th><th>frames outside</th><th>frames with a limb &gt;10% off</th><th>max limb stretch</th></tr>";
    for (const auto& s : e.systems)
    {
        const auto& m = s.metrics;
        h << "<tr><td>" << escape (s.name) << "</td><td>" << number (m.value ("mse", NAN)) << "</td><td>" << number (m.value ("fgd", NAN), 6)
          << "</td><td>" << number (m.value ("bc", NAN)) << "</td><td>" << number (m.value ("bc_motion_to_music", NAN)) << "</td><td>"
          << number (m.value ("diversity", NAN), 6) << "</td><td>" << number (m.value ("se_l1", NAN)) << "</td><td>"
          << m.value ("frames_outside", 0) << "</td><td>" << m.value ("frames_stretched_10pc", 0) << "</td><td>"
          << number (100.0 * m.value ("max_bone_stretch", 0.0), 3) << " %</td></tr>";
    }
    return h.str() + "</table>";
}

/** A sentence on the beats the model followed (its own beat finder's or given ones) and the motion's BC to them. */
std::string followedText (const std::vector<double>& followed, const BeatConsistencyBoth& bc)
{
    if (followed.empty())
        return {};
    std::ostringstream h;
    h << "<p>The model followed " << followed.size() << " beats (grey: its beat finder's, or those given with --beats): beat consistency to them "
      << "music&rarr;motion " << number (bc.musicToMotion.score) << ", motion&rarr;music " << number (bc.motionToMusic.score) << ".</p>";
    return h.str();
}

/** Vertical ticks at the given times on one row of a timeline. */
std::string tickRow (const std::vector<double>& seconds, double duration, int row, const char* colour, const std::string& label)
{
    std::ostringstream s;
    const double width = 860, y = 20 + row * 26;
    s << "<text x='0' y='" << y + 12 << "' font-size='11'>" << escape (label) << "</text>";
    for (double t : seconds)
        s << "<line x1='" << 140 + t / duration * width << "' x2='" << 140 + t / duration * width << "' y1='" << y << "' y2='" << y + 16
          << "' stroke='" << colour << "' stroke-width='1.5'/>";
    return s.str();
}

/** Music beats on the first row, the beats the model followed on the next (when given), then each motion's
    beats, over a time axis of the given duration. */
std::string beatTimeline (const std::vector<double>& music, const std::vector<std::pair<std::string, const Motion*>>& motions,
                          double duration, const std::vector<double>& followed = {})
{
    const std::size_t first = followed.empty() ? 1 : 2, rows = first + motions.size();
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' width='1010' height='" << 30 + 26 * rows << "'>";
    s << tickRow (music, duration, 0, "#000", "music beats");
    if (! followed.empty())
        s << tickRow (followed, duration, 1, "#777", "beats followed");
    for (std::size_t k = 0; k < motions.size(); ++k)
        s << tickRow (motionBeats (*motions[k].second).seconds, duration, int (first + k), palette[k % 8], motions[k].first);
    const double y = 30 + 26 * rows - 4;
    for (int t = 0; t <= int (duration); t += 5)
        s << "<text x='" << 140 + t / duration * 860 << "' y='" << y << "' font-size='9'>" << t << " s</text>";
    return s.str() + "</svg>";
}

std::string beatTimeline (const Evaluation& e, std::size_t clip)
{
    std::vector<std::pair<std::string, const Motion*>> motions;
    for (const auto& system : e.systems)
        motions.emplace_back (system.name, &system.motions[clip]);
    return beatTimeline (e.musicBeatSeconds[clip], motions, e.mels[clip].frames / 90.0);
}

std::string polyline (const std::vector<double>& values, double lo, double hi, double width, double height, const char* colour)
{
    std::ostringstream s;
    s << "<polyline fill='none' stroke='" << colour << "' stroke-width='1' points='";
    for (std::size_t i = 0; i < values.size(); ++i)
        s << 40 + double (i) / double (std::max<std::size_t> (1, values.size() - 1)) * width << ","
          << 10 + (1.0 - (values[i] - lo) / std::max (1e-12, hi - lo)) * height << " ";
    return s.str() + "'/>";
}

/** The right wrist's x and y over time, one panel each, for the given motions. */
std::string wristPanels (const std::vector<const Motion*>& motions)
{
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' width='1010' height='240'>";
    for (int axis = 0; axis < 2; ++axis)
        for (std::size_t k = 0; k < motions.size(); ++k)
        {
            std::vector<double> v;
            for (int f = 0; f < motions[k]->frames; ++f)
                v.push_back (axis == 0 ? motions[k]->x (f, 10) : motions[k]->y (f, 10));
            s << "<g transform='translate(0," << axis * 115 << ")'>" << polyline (v, 0, 1, 950, 100, palette[k % 8]) << "</g>";
        }
    return s.str() + "<text x='0' y='60' font-size='11'>x</text><text x='0' y='175' font-size='11'>y</text></svg>";
}

std::string trajectories (const Evaluation& e, std::size_t clip)
{
    std::vector<const Motion*> motions;
    for (std::size_t k = 0; k < e.systems.size(); ++k)
        if (k != 1 && k != 2) // the reference rows without motion of their own are left out of the picture
            motions.push_back (&e.systems[k].motions[clip]);
    return wristPanels (motions);
}

std::string lossCurves (const std::string& log)
{
    std::vector<double> loss, val;
    for (const auto& r : JsonLog::read (log))
    {
        if (r.contains ("loss")) loss.push_back (std::log10 (std::max (1e-12, r["loss"].get<double>())));
        if (r.contains ("val_loss")) val.push_back (std::log10 (std::max (1e-12, r["val_loss"].get<double>())));
    }
    if (loss.empty())
        return "<p>No loss records in " + escape (log) + ".</p>";
    double lo = 1e9, hi = -1e9;
    for (auto* series : { &loss, &val })
        for (double v : *series)
            lo = std::min (lo, v), hi = std::max (hi, v);
    return "<svg width='1010' height='240'>" + polyline (loss, lo, hi, 950, 200, "#1f77b4") + polyline (val, lo, hi, 950, 200, "#d0342c")
         + "<text x='0' y='20' font-size='11'>log10 loss: train (blue), val (red); from " + escape (log) + "</text></svg>";
}
} // namespace

BeatReportScores writeBeatReport (const std::string& htmlPath, const std::string& svgPath, const std::string& title,
                                  const MelFrames& mel, const Motion& motion, const std::vector<double>& followed)
{
    const auto music = musicBeats (mel).seconds;
    const auto moves = motionBeats (motion).seconds;
    const BeatReportScores scores { beatConsistencyCorrected (music, moves),
                                    followed.empty() ? BeatConsistencyBoth {} : beatConsistencyCorrected (followed, moves) };
    const auto& bc = scores.tracker;
    const auto svg = beatTimeline (music, { { "motion", &motion } }, mel.frames / 90.0, followed);
    writeTextAtomically (svgPath, svg);
    std::ostringstream h;
    h << "<!doctype html><html><head><meta charset='utf-8'><title>Ictus: " << escape (title) << "</title></head>"
      << "<body style='font-family:sans-serif;margin:2em'><h1>" << escape (title) << "</h1><p>" << music.size()
      << " music beats (beat tracker), " << moves.size() << " motion beats (speed minima); beat consistency "
      << "music&rarr;motion " << number (bc.musicToMotion.score) << ", motion&rarr;music " << number (bc.motionToMusic.score)
      << " (sigma 0.1 s).</p>" << followedText (followed, scores.followed) << svg << "<h2>Right wrist trajectory</h2>" << wristPanels ({ &motion }) << "</body></html>\n";
    writeTextAtomically (htmlPath, h.str());
    return scores;
}

void writeHtmlReport (const std::string& path, const Evaluation& e, const std::string& trainingLog, int clips)
{
    std::ostringstream h;
    h << "<!doctype html><html><head><meta charset='utf-8'><title>Ictus evaluation</title><style>"
      << "body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse}"
      << "td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}td:first-child{text-align:left}</style></head><body>";
    h << "<h1>Ictus evaluation</h1><p>" << escape (e.settings.data) << " / " << escape (e.settings.split) << ", " << e.clipNames.size()
      << " clips, protocol <b>" << escape (e.settings.protocol) << "</b>, features " << escape (e.settings.features) << ", "
      << e.settings.steps << " DDIM steps, guidance ";
    if (e.settings.guidance >= 0.0f)
        h << e.settings.guidance;
    else
        h << "as each model's default";
    h << ".</p>" << table (e);
    for (std::size_t c = 0; c < std::min<std::size_t> (std::size_t (std::max (clips, 0)), e.clipNames.size()); ++c)
        h << "<h2>Clip " << escape (e.clipNames[c]) << ": beats</h2>" << beatTimeline (e, c) << "<h3>Right wrist trajectory</h3>" << trajectories (e, c);
    if (! trainingLog.empty())
        h << "<h2>Training</h2>" << lossCurves (trainingLog);
    h << "</body></html>\n";
    writeTextAtomically (path, h.str());
}

std::string escapeHtml (const std::string& text)
{
    std::string out;
    for (char c : text)
        out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string (1, c);
    return out;
}

} // namespace ictus::cli
