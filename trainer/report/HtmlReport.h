#pragma once

#include "report/Evaluation.h"
#include "metrics/BeatConsistency.h"

#include <string>
#include <vector>

namespace ictus::cli
{

/** Text made safe for HTML text and attributes: <, >, &, " and ' as entities. */
std::string escapeHtml (const std::string& text);

/** Writes the evaluation as one self-contained HTML file (script and data inline, no network): the metric table,
    sortable; for each of the first `clips` clips the systems' conductors played side by side, the music- versus
    motion-beat timeline and the right wrist's trajectory, with axes, units and legends; and the loss curves of a
    training log (JSON lines) when one is given. Atomic. */
void writeHtmlReport (const std::string& path, const Evaluation& evaluation, const std::string& trainingLog,
                      int clips = 3);

/** The beat consistencies a beat report shows: to the tracker's beats and to the beats the model followed. */
struct BeatReportScores
{
    BeatConsistencyBoth tracker;  ///< against the beat tracker's beats
    BeatConsistencyBoth followed; ///< against the beats the model followed (zero when it followed none)
};

/** The music a beat report plays with the conductor. */
struct ReportMusic
{
    std::string file;   ///< the audio file (empty: no music, the page plays by the clock)
    double start = 0.0; ///< where the motion's first frame is in the file, in seconds
    bool embed = false; ///< the whole file inside the page (base64) instead of a path relative to it
};

/** The beat timeline of one generated piece (music beats of the tracker against the motion's beats, as in the paper's
    Figure 2; between them the beats the model followed, when it had any) as an SVG file, and one self-contained HTML
    page to watch: the conductor animated on a canvas with the music's <audio>, the beat timeline over seconds with a
    playhead, both wrists' trajectories with axes and units, and the figures (both beat-consistency directions).
    Atomic. Returns the beat consistencies it shows. */
BeatReportScores writeBeatReport (const std::string& htmlPath, const std::string& svgPath, const std::string& title,
                                  const MelFrames& mel, const Motion& motion, const std::vector<double>& followed = {},
                                  const ReportMusic& music = {});

} // namespace ictus::cli
