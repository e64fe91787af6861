#include "RestPose.h"

#include <cmath>

namespace ictus
{

const float* RestPose::mean()
{
    static const float pose[layout::joints * 2] = { 0.506f, 0.409f, 0.527f, 0.387f, 0.487f, 0.385f, 0.554f,
                                                    0.383f, 0.452f, 0.378f, 0.601f, 0.479f, 0.399f, 0.483f,
                                                    0.652f, 0.596f, 0.344f, 0.612f, 0.625f, 0.603f, 0.344f,
                                                    0.632f, 0.563f, 0.751f, 0.437f, 0.750f };
    return pose;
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
