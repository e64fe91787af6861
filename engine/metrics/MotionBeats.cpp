// Motion beats (spec §7): strict local minima of the summed joint speed. Torch-free, so that a plugin host test can
// check the beats of the motion a loaded plugin made without linking libtorch.
#include "metrics/MotionBeats.h"

#include "ictus/Error.h"

#include <algorithm>
#include <cmath>

namespace ictus
{

std::vector<double> motionSpeed (const float* xy, int frames, int joints)
{
    check (frames >= 0 && joints > 0, "motion beats: the motion needs at least one joint");
    std::vector<double> speed (std::size_t (frames), 0.0);
    const std::size_t stride = std::size_t (joints) * 2;
    for (int t = 1; t < frames; ++t)
        for (int j = 0; j < joints; ++j)
        {
            const float* now = xy + std::size_t (t) * stride + std::size_t (j) * 2;
            const double dx = double (now[0]) - double (now[-std::ptrdiff_t (stride)]);
            const double dy = double (now[1]) - double (now[1 - std::ptrdiff_t (stride)]);
            speed[std::size_t (t)] += std::sqrt (dx * dx + dy * dy);
        }
    return speed;
}

std::vector<int> strictLocalMinima (const std::vector<double>& values, int order)
{
    check (order >= 1, "argrelextrema: order must be at least 1");
    const int n = int (values.size());
    std::vector<int> minima;
    for (int i = 0; i < n; ++i)
    {
        bool isMin = true;
        for (int shift = 1; shift <= order && isMin; ++shift)
        {
            const double plus = values[std::size_t (std::min (n - 1, i + shift))];
            const double minus = values[std::size_t (std::max (0, i - shift))];
            isMin = values[std::size_t (i)] < plus && values[std::size_t (i)] < minus;
        }
        if (isMin)
            minima.push_back (i);
    }
    return minima;
}

Beats motionBeats (const float* xy, int frames, int joints, double fps, int order)
{
    Beats beats;
    beats.frames = strictLocalMinima (motionSpeed (xy, frames, joints), order);
    for (int f : beats.frames)
        beats.seconds.push_back (f / fps);
    return beats;
}

Beats motionBeats (const Motion& motion, int order)
{
    check (motion.xy.size() == std::size_t (motion.frames) * layout::joints * layout::coords,
           "motion beats: the motion holds " + std::to_string (motion.xy.size()) + " values, expected frames x 13 x 2");
    return motionBeats (motion.xy.data(), motion.frames, layout::joints, layout::motionFps, order);
}

} // namespace ictus
