#pragma once

#include "ictus/Types.h"

#include <cmath>

namespace ictus::test
{

/** A synthetic conductor in ConductorMotion100 coordinates built by 2D forward kinematics, so every bone keeps its
    length: the body sways, the shoulders and head tilt, both arms beat at different rates. */
inline Motion conductingMotion (int frames)
{
    Motion motion;
    motion.frames = frames;
    motion.xy.resize (std::size_t (frames) * layout::joints * 2);
    for (int f = 0; f < frames; ++f)
    {
        const double t = f / 30.0;
        float* p = motion.xy.data() + std::size_t (f) * layout::joints * 2;
        auto set = [p] (int j, double x, double y) { p[2 * j] = float (x), p[2 * j + 1] = float (y); };
        auto polar = [] (double cx, double cy, double length, double angle, double& x, double& y)
        { x = cx + length * std::cos (angle), y = cy + length * std::sin (angle); };
        const double hx = 0.5 + 0.02 * std::sin (0.7 * t), hy = 0.75 + 0.01 * std::cos (0.5 * t);
        const double hipTilt = 0.05 * std::sin (0.9 * t);
        set (11, hx + 0.063 * std::cos (hipTilt), hy + 0.063 * std::sin (hipTilt));
        set (12, hx - 0.063 * std::cos (hipTilt), hy - 0.063 * std::sin (hipTilt));
        double nx, ny;
        polar (hx, hy, 0.27, -M_PI / 2 + 0.08 * std::sin (0.6 * t), nx, ny);
        const double shoulderTilt = 0.1 * std::sin (1.1 * t);
        const double lsx = nx + 0.1 * std::cos (shoulderTilt), lsy = ny + 0.1 * std::sin (shoulderTilt);
        const double rsx = nx - 0.1 * std::cos (shoulderTilt), rsy = ny - 0.1 * std::sin (shoulderTilt);
        set (5, lsx, lsy);
        set (6, rsx, rsy);
        double x, y, ex, ey;
        polar (lsx, lsy, 0.13, 1.2 + 0.6 * std::sin (2 * M_PI * 1.0 * t), ex, ey);
        set (7, ex, ey);
        polar (ex, ey, 0.12, 0.2 + 1.2 * std::sin (2 * M_PI * 1.0 * t + 0.5), x, y);
        set (9, x, y);
        polar (rsx, rsy, 0.13, M_PI - 1.2 - 0.5 * std::sin (2 * M_PI * 0.8 * t), ex, ey);
        set (8, ex, ey);
        polar (ex, ey, 0.12, M_PI - 0.2 - 1.4 * std::sin (2 * M_PI * 0.8 * t + 0.3), x, y);
        set (10, x, y);
        const double headAngle = -M_PI / 2 + 0.15 * std::sin (0.8 * t);
        double fx, fy;
        polar (nx, ny, 0.075, headAngle, fx, fy);
        set (0, fx, fy);
        polar (fx, fy, 0.02, headAngle - 0.9, x, y);
        set (1, x, y);
        polar (x, y, 0.03, headAngle - 1.8, ex, ey);
        set (3, ex, ey);
        polar (fx, fy, 0.02, headAngle + 0.9 + M_PI, x, y);
        set (2, x, y);
        polar (x, y, 0.03, headAngle + 1.8 + M_PI, ex, ey);
        set (4, ex, ey);
    }
    return motion;
}

} // namespace ictus::test
