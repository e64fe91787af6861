#include "report/HtmlReport.h"
#include "report/ReportPage.h"
#include "core/AtomicFile.h"
#include "metrics/BeatConsistency.h"
#include "beats/Beats.h"
#include "metrics/MotionBeats.h"
#include "support/JsonLog.h"

#include <cmath>
#include <sstream>

using nlohmann::json;

namespace ictus::cli
{

namespace
{
const char* const palette[] = { "#222", "#888", "#bbb", "#d0342c", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e" };

/** Vertical ticks at the given times on one row of the SVG timeline. */
std::string tickRow (const std::vector<double>& seconds, double duration, int row, const char* colour,
                     const std::string& label)
{
    std::ostringstream s;
    const double width = 860, y = 20 + row * 26;
    s << "<text x='0' y='" << y + 12 << "' font-size='11'>" << escapeHtml (label) << "</text>";
    for (double t : seconds)
        s << "<line x1='" << 140 + t / duration * width << "' x2='" << 140 + t / duration * width << "' y1='" << y
          << "' y2='" << y + 16 << "' stroke='" << colour << "' stroke-width='1.5'/>";
    return s.str();
}

/** The standalone SVG timeline: music beats on the first row, the beats the model followed on the next (when it
    followed any), then the motion's beats, over a time axis in seconds. */
std::string beatTimelineSvg (const std::vector<double>& music, const Motion& motion, double duration,
                             const std::vector<double>& followed)
{
    const int rows = followed.empty() ? 2 : 3;
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' width='1010' height='" << 44 + 26 * rows << "'>";
    s << tickRow (music, duration, 0, "#000", "music beats");
    if (! followed.empty())
        s << tickRow (followed, duration, 1, "#777", "beats followed");
    s << tickRow (motionBeats (motion).seconds, duration, rows - 1, palette[3], "motion");
    const double y = 20 + 26 * rows;
    s << "<line x1='140' x2='1000' y1='" << y << "' y2='" << y << "' stroke='#444'/>";
    const int step = duration > 120 ? 30 : duration > 40 ? 10 : duration > 10 ? 5 : 1;
    for (int t = 0; t <= int (duration); t += step)
        s << "<line x1='" << 140 + t / duration * 860 << "' x2='" << 140 + t / duration * 860 << "' y1='" << y
          << "' y2='" << y + 4 << "' stroke='#444'/><text x='" << 140 + t / duration * 860 << "' y='" << y + 16
          << "' font-size='10' text-anchor='middle'>" << t << "</text>";
    return s.str() + "<text x='570' y='" + std::to_string (int (y) + 30)
           + "' font-size='11' text-anchor='middle'>time (s)</text></svg>";
}

json timelineRow (const std::string& label, const std::vector<double>& times, const std::string& colour)
{
    return { { "label", label }, { "times", secondsData (times) }, { "colour", colour } };
}

/** Two plots, x and y over [0, duration] seconds, of the given joints of the given motions (indices into the page's
 * motions). */
void wristPlots (json& views, const std::string& id, double duration, const std::vector<json>& series)
{
    const char* const axes[] = { "x, right (unit square)", "y, down (unit square)" };
    for (int axis = 0; axis < 2; ++axis)
    {
        json plot = { { "type", "plot" },       { "canvas", id + (axis ? "-y" : "-x") },
                      { "xLabel", "time (s)" }, { "yLabel", axes[axis] },
                      { "down", axis == 1 },    { "x0", 0 },
                      { "x1", duration },       { "series", json::array() } };
        for (auto s : series)
        {
            s["axis"] = axis;
            plot["series"].push_back (s);
        }
        views.push_back (plot);
    }
}

std::string wristCanvases (const std::string& id)
{
    return "<canvas id='" + id + "-x' width='1000' height='220'></canvas><canvas id='" + id
           + "-y' width='1000' height='220'></canvas>";
}

std::string canvas (const std::string& id, int width, int height)
{
    return "<canvas id='" + id + "' width='" + std::to_string (width) + "' height='" + std::to_string (height)
           + "'></canvas>";
}

const char* const coordinates = "<p>Each wrist's position over time in ConductorMotion100's coordinates: the picture "
                                "is the unit square (0 to 1 across "
                                "and down), a shoulder width is about 0.2, and y points down as in the picture, so a "
                                "raised hand is higher on the plot.</p>";

std::string row (const std::string& name, const std::string& value)
{
    return "<tr><td>" + name + "</td><td>" + value + "</td></tr>";
}

std::string figuresTable (std::size_t music, std::size_t moves, const BeatReportScores& scores, std::size_t followed,
                          const Motion& motion)
{
    std::ostringstream h;
    h << "<table class='figures'>" << row ("music beats (beat tracker)", std::to_string (music))
      << row ("motion beats (minima of the joints' speed)", std::to_string (moves))
      << row ("beat consistency music&rarr;motion", cellNumber (scores.tracker.musicToMotion.score, 3))
      << row ("beat consistency motion&rarr;music", cellNumber (scores.tracker.motionToMusic.score, 3));
    if (followed > 0)
        h << row ("beats the model followed", std::to_string (followed))
          << row ("to them, music&rarr;motion", cellNumber (scores.followed.musicToMotion.score, 3))
          << row ("to them, motion&rarr;music", cellNumber (scores.followed.motionToMusic.score, 3));
    h << row ("length",
              cellNumber (motion.seconds(), 4) + " s, " + std::to_string (motion.frames) + " frames at 30 fps")
      << "</table>"
      << "<p>Beat consistency is the mean, over the beats of one, of how near the closest beat of the other is "
      << "(a Gaussian of the distance, sigma 0.1 s): 1 when every beat has one at the same moment.</p>";
    return h.str();
}

std::string metricCell (const json& m, const char* key, int digits, double scale = 1.0)
{
    const double v = m.value (key, NAN) * scale;
    return "<td data-v='" + (std::isfinite (v) ? cellNumber (v, 8) : std::string()) + "'>" + cellNumber (v, digits)
           + "</td>";
}

std::string table (const Evaluation& e)
{
    std::ostringstream h;
    h << "<table class='sortable'><thead><tr><th>system</th><th>MSE (unit square&sup2;)</th><th>FGD</th><th>BC "
         "music&rarr;motion</th>"
      << "<th>BC motion&rarr;music</th><th>Diversity</th><th>SE (L1)</th><th>frames outside</th><th>frames with a limb "
         "&gt;10 % off</th>"
      << "<th>max limb stretch (%)</th></tr></thead><tbody>";
    for (const auto& s : e.systems)
        h << "<tr><td>" << escapeHtml (s.name) << "</td>" << metricCell (s.metrics, "mse", 4)
          << metricCell (s.metrics, "fgd", 6) << metricCell (s.metrics, "bc", 4)
          << metricCell (s.metrics, "bc_motion_to_music", 4) << metricCell (s.metrics, "diversity", 6)
          << metricCell (s.metrics, "se_l1", 4) << metricCell (s.metrics, "frames_outside", 6)
          << metricCell (s.metrics, "frames_stretched_10pc", 6) << metricCell (s.metrics, "max_bone_stretch", 3, 100.0)
          << "</tr>";
    return h.str()
           + "</tbody></table><p>Click a heading to sort by it (again to reverse). MSE: mean squared distance to the "
             "ground truth per "
             "coordinate; FGD: Fr&eacute;chet distance of ST-GCN features to the ground truth's (lower is more like "
             "it); BC: beat "
             "consistency (0 to 1) of the motion's beats with the music's, and the other way; Diversity: mean feature "
             "distance "
             "between clips (higher is more varied); SE (L1): feature distance to the ground truth; frames outside: "
             "frames with a "
             "keypoint outside the picture; limb off: frames with a limb more than 10 % off its mean length, the "
             "largest such "
             "stretch in the last column.</p>";
}

/** The systems with motion of their own (not the mean pose or another clip's). */
std::vector<std::size_t> drawnSystems (const Evaluation& e)
{
    std::vector<std::size_t> rows;
    for (std::size_t k = 0; k < e.systems.size(); ++k)
        if (k != 1 && k != 2)
            rows.push_back (k);
    return rows;
}

/** One clip: the systems' conductors side by side, played by the clock, their beats and right wrists. */
std::string clipSection (const Evaluation& e, std::size_t clip, json& data)
{
    const auto id = "clip" + std::to_string (clip);
    const auto rows = drawnSystems (e);
    const double duration = e.mels[clip].frames / double (layout::melFps);
    auto transport = transportData (id, duration, false, 0.0, clip == 0);
    json conductor = { { "type", "conductor" },
                       { "canvas", id + "-conductor" },
                       { "figures", json::array() },
                       { "beats", secondsData (e.musicBeatSeconds[clip]) } };
    json timeline = {
        { "type", "timeline" }, { "canvas", id + "-beats" }, { "duration", duration }, { "rows", json::array() }
    };
    timeline["rows"].push_back (timelineRow ("music beats", e.musicBeatSeconds[clip], "#000"));
    std::vector<json> wrists;
    for (std::size_t k : rows)
    {
        const auto& motion = e.systems[k].motions[clip];
        const int index = int (data["motions"].size());
        data["motions"].push_back (motionData (motion));
        conductor["figures"].push_back ({ { "name", e.systems[k].name }, { "motion", index } });
        timeline["rows"].push_back (timelineRow (e.systems[k].name, motionBeats (motion).seconds, palette[k % 8]));
        wrists.push_back (
            { { "label", e.systems[k].name }, { "colour", palette[k % 8] }, { "motion", index }, { "joint", 10 } });
    }
    transport["views"].push_back (conductor);
    transport["views"].push_back (timeline);
    wristPlots (transport["views"], id + "-wrist", duration, wrists);
    data["transports"].push_back (transport);
    const int cell = int (std::min (300.0, 1000.0 / double (rows.size()) - 12));
    return "<h2>Clip " + escapeHtml (e.clipNames[clip]) + "</h2>" + canvas (id + "-conductor", 1000, cell + 34)
           + transportControls (id)
           + "<p>An evaluation has no audio: the clock plays the clip; each frame flashes orange on the music's "
             "beats.</p>"
           + "<h3>Beats</h3>" + canvas (id + "-beats", 1000, 24 * int (timeline["rows"].size()) + 50)
           + "<h3>Right wrist trajectory</h3>" + coordinates + wristCanvases (id + "-wrist");
}

/** The loss curves of a training log, over training steps, on a log scale. */
std::string lossCurves (const std::string& log, json& data)
{
    json train = {
        { "label", "train loss" }, { "colour", "#1f77b4" }, { "xs", json::array() }, { "values", json::array() }
    };
    json val = {
        { "label", "validation loss" }, { "colour", "#d0342c" }, { "xs", json::array() }, { "values", json::array() }
    };
    double index = 0;
    for (const auto& r : JsonLog::read (log))
    {
        const double step = r.contains ("step") ? r["step"].get<double>() : index;
        index += 1;
        for (const auto& [key, series] :
             { std::pair<const char*, json*> { "loss", &train }, std::pair<const char*, json*> { "val_loss", &val } })
            if (r.contains (key) && r[key].is_number())
            {
                (*series)["xs"].push_back (step);
                (*series)["values"].push_back (r[key].get<double>());
            }
    }
    if (train["values"].empty())
        return "<p>No loss records in " + escapeHtml (log) + ".</p>";
    json plot = {
        { "type", "plot" }, { "canvas", "loss" },   { "xLabel", "training step" }, { "yLabel", "loss (log scale)" },
        { "log", true },    { "series", { train } }
    };
    if (! val["values"].empty())
        plot["series"].push_back (val);
    data["plots"].push_back (plot);
    return "<p>From " + escapeHtml (log) + ".</p>" + canvas ("loss", 1000, 300);
}

/** Which model files made the figures (path and SHA-256) and which of the split's folders were left out. */
std::string provenance (const Evaluation& e)
{
    std::string html; // paragraphs, not list items: the page's script lists its errors as those
    for (const auto& system : e.systems)
        if (! system.file.empty())
            html += "<p class='model'>" + escapeHtml (system.name) + ": " + escapeHtml (system.file) + " (sha256 <code>"
                    + escapeHtml (system.sha256) + "</code>)</p>";
    if (! e.skippedClips.empty())
    {
        html += "<p><b>Not evaluated: " + std::to_string (e.skippedClips.size()) + " of the split's folders</b>";
        for (const auto& why : e.skippedClips)
            html += "<br>" + escapeHtml (why);
        html += "</p>";
    }
    return html;
}

} // namespace

BeatReportScores writeBeatReport (const std::string& htmlPath, const std::string& svgPath, const std::string& title,
                                  const MelFrames& mel, const Motion& motion, const std::vector<double>& followed,
                                  const ReportMusic& music)
{
    const auto musicBeatTimes = musicBeats (mel).seconds;
    const auto moves = motionBeats (motion).seconds;
    const BeatReportScores scores { beatConsistencyCorrected (musicBeatTimes, moves),
                                    followed.empty() ? BeatConsistencyBoth {}
                                                     : beatConsistencyCorrected (followed, moves) };
    const double duration = mel.frames / double (layout::melFps);
    writeTextAtomically (svgPath, beatTimelineSvg (musicBeatTimes, motion, duration, followed));

    json data = { { "motions", { motionData (motion) } }, { "transports", json::array() } };
    const auto src = music.file.empty() ? std::string() : audioSource (music.file, htmlPath, music.embed);
    auto transport = transportData ("piece", duration, ! src.empty(), music.start, true);
    transport["views"].push_back ({ { "type", "conductor" },
                                    { "canvas", "conductor" },
                                    { "figures", { { { "name", "generated" }, { "motion", 0 } } } },
                                    { "beats", secondsData (followed.empty() ? musicBeatTimes : followed) } });
    json timeline = {
        { "type", "timeline" }, { "canvas", "beats" }, { "duration", duration }, { "rows", json::array() }
    };
    timeline["rows"].push_back (timelineRow ("music beats", musicBeatTimes, "#000"));
    if (! followed.empty())
        timeline["rows"].push_back (timelineRow ("beats followed", followed, "#888"));
    timeline["rows"].push_back (timelineRow ("motion beats", moves, palette[3]));
    transport["views"].push_back (timeline);
    wristPlots (
        transport["views"], "wrist", duration,
        { { { "label", "left wrist (keypoint 9)" }, { "colour", "#2ca02c" }, { "motion", 0 }, { "joint", 9 } },
          { { "label", "right wrist (keypoint 10)" }, { "colour", "#d0342c" }, { "motion", 0 }, { "joint", 10 } } });
    data["transports"].push_back (transport);

    std::ostringstream h;
    h << pageStart ("Ictus: " + title) << "<h1>" << escapeHtml (title)
      << "</h1><p>The conductor Ictus generated for this music";
    if (music.start > 0)
        h << ", from " << cellNumber (music.start, 6) << " s into the file";
    h << ". Play it to watch the conductor with the music; click the beats or a plot to go to that moment.</p>"
      << "<div class='player'><div>" << canvas ("conductor", 440, 470) << transportControls ("piece", src) << "<p>"
      << (src.empty() ? "No music in this page: the clock plays the motion. " : "")
      << "The frame flashes orange on the beats " << (followed.empty() ? "of the beat tracker" : "the model followed")
      << ".</p></div><div><h2>Figures</h2>"
      << figuresTable (musicBeatTimes.size(), moves.size(), scores, followed.size(), motion) << "</div></div>"
      << "<h2>Beats</h2><p>Black: the music's beats (beat tracker)"
      << (followed.empty() ? "" : "; grey: the beats the model followed")
      << "; red: the motion's beats. The pink line is the playhead.</p>"
      << canvas ("beats", 1000, 24 * int (timeline["rows"].size()) + 50) << "<h2>Wrist trajectories</h2>" << coordinates
      << wristCanvases ("wrist") << pageEnd (data);
    writeTextAtomically (htmlPath, h.str());
    return scores;
}

void writeHtmlReport (const std::string& path, const Evaluation& e, const std::string& trainingLog, int clips)
{
    json data = { { "motions", json::array() }, { "transports", json::array() }, { "plots", json::array() } };
    std::ostringstream h;
    h << pageStart ("Ictus evaluation") << "<h1>Ictus evaluation</h1><p>" << escapeHtml (e.settings.data) << " / "
      << escapeHtml (e.settings.split) << ", " << e.clipNames.size() << " clips, protocol <b>"
      << escapeHtml (e.settings.protocol) << "</b>, features " << escapeHtml (e.settings.features) << ", "
      << (e.settings.steps > 0 ? std::to_string (e.settings.steps) : std::string ("each model's default"))
      << " DDIM steps, guidance ";
    if (e.settings.guidance >= 0.0f)
        h << e.settings.guidance;
    else
        h << "as each model's default";
    h << ", seed " << e.settings.seed << ".</p>" << provenance (e) << table (e);
    for (std::size_t c = 0; c < std::min<std::size_t> (std::size_t (std::max (clips, 0)), e.clipNames.size()); ++c)
        h << clipSection (e, c, data);
    if (! trainingLog.empty())
        h << "<h2>Training</h2>" << lossCurves (trainingLog, data);
    writeTextAtomically (path, h.str() + pageEnd (data));
}

std::string escapeHtml (const std::string& text)
{
    std::string out;
    for (char c : text)
        out += c == '<'    ? "&lt;"
               : c == '>'  ? "&gt;"
               : c == '&'  ? "&amp;"
               : c == '"'  ? "&quot;"
               : c == '\'' ? "&#39;"
                           : std::string (1, c);
    return out;
}

} // namespace ictus::cli
