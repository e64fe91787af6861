#pragma once

#include "commands/Evaluation.h"

#include <string>
#include <utility>

namespace ictus::cli
{

/** Writes the evaluation as one self-contained HTML file (inline SVG plots): the metric table, music- versus
    motion-beat timelines and wrist trajectories for the first `clips` clips, and the loss curves of a training
    log (JSON lines) when one is given. Atomic. */
void writeHtmlReport (const std::string& path, const Evaluation& evaluation, const std::string& trainingLog, int clips = 3);

/** The beat timeline of one generated piece (music beats of the tracker against the motion's beats, as in the paper's
    Figure 2; between them the beats the model followed, when it had any) as an SVG file, and the same with both
    beat-consistency directions and the right wrist's trajectory as one HTML file. Atomic. Returns the two BC values
    (music->motion, motion->music) against the tracker's beats. */
std::pair<double, double> writeBeatReport (const std::string& htmlPath, const std::string& svgPath, const std::string& title,
                                           const MelFrames& mel, const Motion& motion, const std::vector<double>& followed = {});

} // namespace ictus::cli
