#pragma once

#include "ictus/Types.h"

#include <string>
#include <vector>

namespace ictus::synth
{

/** Draws a row of skeleton frames (limbs of §8, wrist traces of the previous 30 frames) into a PNG. */
void drawFrames (const Motion& motion, const std::vector<int>& frames, const std::string& pngPath);

/** Draws the wrists' 2D paths over [from, to) seconds and the summed-speed envelope with true and motion beats. */
void drawTrajectory (const Motion& motion, const std::vector<double>& trueBeats, const std::vector<double>& motionBeats,
                     double from, double to, const std::string& title, const std::string& pngPath);

/** Draws [from, to) seconds of a 90 Hz mel (row 0 = highest band at the top) with the true beats marked. */
void drawMel (const MelFrames& mel, const std::vector<double>& trueBeats, double from, double to,
              const std::string& pngPath);

} // namespace ictus::synth
