#pragma once

#include "commands/Evaluation.h"

#include <string>

namespace ictus::cli
{

/** Writes the evaluation as one self-contained HTML file (inline SVG plots): the metric table, music- versus
    motion-beat timelines and wrist trajectories for the first `clips` clips, and the loss curves of a training
    log (JSON lines) when one is given. Atomic. */
void writeHtmlReport (const std::string& path, const Evaluation& evaluation, const std::string& trainingLog, int clips = 3);

} // namespace ictus::cli
