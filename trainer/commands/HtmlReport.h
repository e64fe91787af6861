#pragma once

#include "commands/Evaluation.h"
#include "metrics/BeatConsistency.h"

#include <string>
#include <vector>

namespace ictus::cli
{

/** Text made safe for HTML: <, >, & and " as entities. */
std::string escapeHtml (const std::string& text);

/** Writes the evaluation as one self-contained HTML file (inline SVG plots): the metric table, music- versus
    motion-beat timelines and wrist trajectories for the first `clips` clips, and the loss curves of a training
    log (JSON lines) when one is given. Atomic. */
void writeHtmlReport (const std::string& path, const Evaluation& evaluation, const std::string& trainingLog, int clips = 3);

/** The beat consistencies a beat report shows: to the tracker's beats and to the beats the model followed. */
struct BeatReportScores
{
    BeatConsistencyBoth tracker;  ///< against the beat tracker's beats
    BeatConsistencyBoth followed; ///< against the beats the model followed (zero when it followed none)
};

/** The beat timeline of one generated piece (music beats of the tracker against the motion's beats, as in the paper's
    Figure 2; between them the beats the model followed, when it had any) as an SVG file, and the same with both
    beat-consistency directions and the right wrist's trajectory as one HTML file. Atomic. Returns the
    beat consistencies it shows. */
BeatReportScores writeBeatReport (const std::string& htmlPath, const std::string& svgPath, const std::string& title,
                                  const MelFrames& mel, const Motion& motion, const std::vector<double>& followed = {});

} // namespace ictus::cli
