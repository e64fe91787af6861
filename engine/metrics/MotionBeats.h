#pragma once

// Motion beats (spec §7): strict local minima of the summed joint speed, for Beat Consistency. Torch-free
// (ictus_beat_consistency), so that a plugin host test can check a plugin's motion without linking libtorch.

#include "beats/Beats.h"

#include <vector>

namespace ictus
{

/** Summed joint speed at 30 Hz: v[0] = 0, v[t] = sum_j |x_j[t] - x_j[t-1]|_2 (spec §7). xy is frames x joints x 2. */
std::vector<double> motionSpeed (const float* xy, int frames, int joints);

/** scipy argrelextrema(values, np.less, order, mode='clip'): strict local minima over +-order (endpoints never). */
std::vector<int> strictLocalMinima (const std::vector<double>& values, int order);

/** Motion beats: strict local minima (order 10) of the summed joint speed; frames and seconds at fps. */
Beats motionBeats (const float* xy, int frames, int joints, double fps = layout::motionFps, int order = 10);

/** motionBeats on a ConductorMotion100 motion (30 fps, 13 joints). */
Beats motionBeats (const Motion& motion, int order = 10);

} // namespace ictus
