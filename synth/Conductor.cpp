// The procedural conductor: a style per clip, the posed body (Body.cpp) normalized as ConductorMotion100, the camera
// framing of the clip, pose-estimation noise.
#include "synth/Conductor.h"
#include "synth/Gesture.h"

#include "data/Skeleton.h"

#include <algorithm>
#include <array>

namespace ictus::synth
{
using namespace detail;

namespace
{

/** A camera framing as concert videos vary: a little zoom, shear and roll, the conductor off centre (mostly sideways),
    the height foreshortened or stretched by a camera above or below. */
Framing drawFraming (Random& rng)
{
    Framing f;
    f.scale = std::exp (std::clamp (rng.normal (0.0, 0.1), -0.25, 0.25));
    f.roll = std::clamp (rng.normal (0.0, 0.035), -0.09, 0.09);
    f.shear = std::clamp (rng.normal (0.0, 0.03), -0.06, 0.06);
    f.offsetX = std::clamp (rng.normal (0.0, 0.03), -0.08, 0.08);
    f.offsetY = std::clamp (rng.normal (0.0, 0.004), -0.01, 0.01);
    f.aspect = std::exp (std::clamp (rng.normal (0.0, 0.06), -0.15, 0.15));
    return f;
}

} // namespace

ConductorStyle drawConductorStyle (uint64_t seed)
{
    Random rng (seed);
    ConductorStyle s;
    s.size = rng.uniform (0.16, 0.3);
    s.dynamicRange = rng.uniform (0.2, 0.55);
    s.centreX = rng.uniform (-0.05, 0.03);
    s.height = rng.uniform (-0.04, 0.05);
    s.rebound = rng.uniform (0.8, 1.6);
    s.smoothness = rng.uniform();
    s.click = rng.uniform (0.0, 0.15);
    s.lead = rng.uniform (0.0, 0.08);
    s.timingJitter = rng.uniform (0.0, 0.02);
    s.leftActivity = rng.uniform (0.5, 1.0);
    s.leftSmoothing = rng.uniform (0.12, 0.4);
    s.restAtSide = rng.chance (0.4);
    s.nod = rng.uniform (0.008, 0.025);
    s.sway = rng.uniform (0.008, 0.03);
    s.upperArm = 0.155 * rng.uniform (0.9, 1.1);
    s.forearm = 0.11 * rng.uniform (0.9, 1.1);
    s.torso = 0.26 * rng.uniform (0.93, 1.07);
    s.hipWidth = 0.126 * rng.uniform (0.9, 1.1);
    s.neck = 0.072 * rng.uniform (0.85, 1.15);
    s.jitter = rng.logUniform (0.0002, 0.0012);
    s.outlierRate = rng.logUniform (0.0005, 0.006);
    s.width = rng.uniform (1.0, 1.7);
    s.bounce = rng.uniform (0.02, 0.045);
    s.lean = rng.uniform (0.015, 0.05);
    s.weightShift = rng.uniform (0.015, 0.035);
    s.shrug = rng.uniform (0.02, 0.05);
    s.headTurn = rng.uniform (0.25, 0.6);
    s.roll = rng.uniform (0.2, 0.45); // the draw an earlier field made, so that the other fields keep their values
    s.facing = std::clamp (rng.normal (0.0, 0.4), -0.7, 0.7);
    s.framing = drawFraming (rng);
    return s;
}

namespace
{

/** Jitter on every coordinate and occasional outlier frames (a joint thrown off for 1-2 frames). */
void addPoseNoise (Motion& m, const ConductorStyle& style, Random& rng)
{
    // AR(1) jitter per coordinate (a pose estimator's error is partly smooth), stationary std = style.jitter
    constexpr double rho = 0.6;
    std::vector<double> state (std::size_t (layout::joints) * 2, 0.0);
    for (int f = 0; f < m.frames; ++f)
        for (int j = 0; j < layout::joints; ++j)
        {
            const double scale = (j >= 7 && j <= 10) ? 1.5
                                 : j <= 4            ? 0.4
                                                     : 1.0; // face keypoints are found more precisely
            for (int c = 0; c < 2; ++c)
            {
                double& e = state[std::size_t (j * 2 + c)];
                e = rho * e + std::sqrt (1 - rho * rho) * rng.normal (0, style.jitter * scale);
                m.xy[(std::size_t (f) * layout::joints + std::size_t (j)) * 2 + std::size_t (c)] += float (e);
            }
        }
    for (int f = 0; f < m.frames; ++f)
    {
        if (! rng.chance (style.outlierRate))
            continue;
        const int joint = rng.weighted ({ 1, 0.5, 0.5, 0.5, 0.5, 1, 1, 2.5, 2.5, 4, 4, 0.5, 0.5 });
        const V jump { rng.normal (0, 0.04), rng.normal (0, 0.04) };
        const int length = rng.integer (1, 2);
        for (int g = f; g < std::min (m.frames, f + length); ++g)
        {
            m.xy[(std::size_t (g) * layout::joints + std::size_t (joint)) * 2] += float (jump.x);
            m.xy[(std::size_t (g) * layout::joints + std::size_t (joint)) * 2 + 1] += float (jump.y);
        }
    }
}

/** The camera's view: the height foreshortened, scale, shear and roll about the hip centre, then the offset. */
void applyFraming (Motion& m, const Framing& f)
{
    const double cx = skeleton::normalization::hipCentreX, cy = skeleton::normalization::hipCentreY;
    const double c = std::cos (f.roll), s = std::sin (f.roll);
    for (std::size_t i = 0; i < m.xy.size(); i += 2)
    {
        const double y = f.aspect * (m.xy[i + 1] - cy), x = m.xy[i] - cx - f.shear * y;
        m.xy[i] = float (cx + f.offsetX + f.scale * (c * x - s * y));
        m.xy[i + 1] = float (cy + f.offsetY + f.scale * (s * x + c * y));
    }
}

/** The framing a camera operator would choose: the drawn one, zoomed out and moved just enough that the whole clip
    stays at least `margin` inside the picture (a clip whose hands would leave it). */
Framing fittedFraming (const Motion& normalized, Framing f, double margin = 0.02)
{
    auto extent = [&] (const Framing& g)
    {
        Motion m = normalized;
        applyFraming (m, g);
        std::array<double, 4> e { 1e9, -1e9, 1e9, -1e9 };
        for (std::size_t i = 0; i < m.xy.size(); i += 2)
        {
            e[0] = std::min (e[0], double (m.xy[i])), e[1] = std::max (e[1], double (m.xy[i]));
            e[2] = std::min (e[2], double (m.xy[i + 1])), e[3] = std::max (e[3], double (m.xy[i + 1]));
        }
        return e;
    };
    auto e = extent (f);
    const double room = 1.0 - 2 * margin;
    const double shrink = std::min ({ 1.0, room / std::max (1e-6, e[1] - e[0]), room / std::max (1e-6, e[3] - e[2]) });
    if (shrink < 1.0)
    {
        f.scale *= shrink;
        e = extent (f);
    }
    f.offsetX += std::max (0.0, margin - e[0]) - std::max (0.0, e[1] - (1.0 - margin));
    f.offsetY += std::max (0.0, margin - e[2]) - std::max (0.0, e[3] - (1.0 - margin));
    return f;
}

} // namespace

Motion conductScore (const Score& score, const ConductorStyle& style, uint64_t seed, bool noisy)
{
    Random rng (seed);
    Random noiseRng = rng.fork (7);
    Motion m = skeleton::normalizeMotion (poseConductor (score, style, rng), 1.0);
    applyFraming (m, fittedFraming (m, style.framing));
    if (noisy)
        addPoseNoise (m, style, noiseRng);
    for (float& v : m.xy)
        v = std::clamp (v, 0.0f, 1.0f);
    return m;
}

} // namespace ictus::synth
