#include "RestPose.h"

#include <cmath>

namespace ictus
{

const float* RestPose::mean()
{
    return datasetMeanPose;
}

Motion RestPose::at (double seconds)
{
    const float* pose = mean();
    Motion m;
    m.frames = 1;
    m.xy.assign (pose, pose + layout::joints * 2);
    const double phase = 2.0 * 3.141592653589793 * seconds / breathSeconds;
    const float breath = float (0.5 - 0.5 * std::cos (phase)); // 0 (out) .. 1 (in)
    const float centre = 0.5f * (pose[5 * 2] + pose[6 * 2]);
    for (int j = 0; j < 11; ++j) // everything above the hips rises
    {
        m.xy[std::size_t (j) * 2 + 1] -= 0.006f * breath;
        if (j >= 5)
            m.xy[std::size_t (j) * 2] += 0.015f * breath * (pose[j * 2] - centre); // the chest widens
    }
    return m;
}

} // namespace ictus
