#pragma once

#include "ictus/Types.h"

namespace ictus
{

/** The conductor before any motion exists: ConductorMotion100's mean pose (the models' motion normalisation, the
    pose a model's output is centred on), breathing gently. */
struct RestPose
{
    /** The mean pose: x, y of the 13 joints in ConductorMotion100 coordinates. */
    static const float* mean();

    /** Seconds per breath. */
    static constexpr double breathSeconds = 4.0;

    /** One frame of the pose at a moment: the upper body rises and the shoulders widen a little with each breath. */
    static Motion at (double seconds);
};

} // namespace ictus
