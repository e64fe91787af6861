#include "data/Skeleton.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ictus::skeleton
{

namespace
{
constexpr std::size_t stride = std::size_t (numJoints) * 2;

std::array<int, numJoints * numJoints> adjacencyCounts()
{
    std::array<int, numJoints * numJoints> adj {};
    for (int j = 0; j < numJoints; ++j)
        adj[std::size_t (j * numJoints + j)] = 1;
    for (auto [a, b] : graphEdges)
    {
        adj[std::size_t (a * numJoints + b)] = 1;
        adj[std::size_t (b * numJoints + a)] = 1;
    }
    return adj;
}

double meanOver (const Motion& m, int joint, int axis)
{
    double sum = 0.0;
    for (int f = 0; f < m.frames; ++f)
        sum += m.xy[std::size_t (f) * stride + std::size_t (joint) * 2 + std::size_t (axis)];
    return sum / m.frames;
}
} // namespace

const char* jointName (int joint)
{
    check (joint >= 0 && joint < numJoints, "joint index " + std::to_string (joint) + " out of range 0..12");
    return jointNames[std::size_t (joint)];
}

std::array<int, numJoints> graphDegrees()
{
    const auto adj = adjacencyCounts();
    std::array<int, numJoints> degree {};
    for (int i = 0; i < numJoints; ++i)
        for (int j = 0; j < numJoints; ++j)
            degree[std::size_t (j)] += adj[std::size_t (i * numJoints + j)];
    return degree;
}

std::vector<float> graphAdjacency()
{
    const auto adj = adjacencyCounts();
    const auto degree = graphDegrees();
    std::vector<float> a (adj.size());
    for (int i = 0; i < numJoints; ++i)
        for (int j = 0; j < numJoints; ++j)
            a[std::size_t (i * numJoints + j)] =
                float (adj[std::size_t (i * numJoints + j)]) / float (degree[std::size_t (j)]);
    return a;
}

void checkMotion (const Motion& motion, const char* what)
{
    const auto expected = std::size_t (std::max (motion.frames, 0)) * stride;
    if (motion.frames < 0 || motion.xy.size() != expected)
        throw Error (std::string (what) + ": motion buffer does not match its frame count (expected "
                     + std::to_string (expected) + " values, got " + std::to_string (motion.xy.size()) + ")");
}

Motion normalizeMotion (const Motion& pixels, double frameWidth)
{
    checkMotion (pixels, "normalizeMotion");
    check (pixels.frames > 0, "normalizeMotion: empty motion");
    check (frameWidth > 0.0, "normalizeMotion: frame width must be positive");
    std::vector<double> xy (pixels.xy.begin(), pixels.xy.end());
    for (auto& v : xy)
        v /= frameWidth;
    Motion scaled { pixels.frames, std::vector<float> (xy.size()) };
    const double shoulder = (meanOver (pixels, leftShoulder, 0) - meanOver (pixels, rightShoulder, 0)) / frameWidth;
    if (! (shoulder > 0.0))
        throw Error ("normalizeMotion: mean shoulder width (left x - right x) is " + std::to_string (shoulder)
                     + ", expected > 0 (a conductor facing the camera has the left shoulder at larger x)");
    const double scale = normalization::shoulderWidth / shoulder;
    double hipX = 0.0, hipY = 0.0;
    for (int f = 0; f < pixels.frames; ++f)
    {
        const auto* p = &xy[std::size_t (f) * stride];
        hipX += (p[leftHip * 2] + p[rightHip * 2]) * scale;
        hipY += (p[leftHip * 2 + 1] + p[rightHip * 2 + 1]) * scale;
    }
    hipX /= 2.0 * pixels.frames;
    hipY /= 2.0 * pixels.frames;
    for (std::size_t i = 0; i < xy.size(); i += 2)
    {
        scaled.xy[i] = float (xy[i] * scale - (hipX - normalization::hipCentreX));
        scaled.xy[i + 1] = float (xy[i + 1] * scale - (hipY - normalization::hipCentreY));
    }
    return scaled;
}

Motion mirrorMotion (const Motion& motion, double axisX)
{
    checkMotion (motion, "mirrorMotion");
    Motion out { motion.frames, std::vector<float> (motion.xy.size()) };
    for (int f = 0; f < motion.frames; ++f)
        for (int j = 0; j < numJoints; ++j)
        {
            const auto from = std::size_t (f) * stride + std::size_t (j) * 2;
            const auto to = std::size_t (f) * stride + std::size_t (mirroredJoint[std::size_t (j)]) * 2;
            out.xy[to] = float (2.0 * axisX - motion.xy[from]);
            out.xy[to + 1] = motion.xy[from + 1];
        }
    return out;
}

std::vector<float> boneLengths (const Motion& motion, const std::vector<JointPair>& limbs)
{
    checkMotion (motion, "boneLengths");
    std::vector<float> lengths;
    lengths.reserve (std::size_t (motion.frames) * limbs.size());
    for (int f = 0; f < motion.frames; ++f)
        for (auto [a, b] : limbs)
        {
            check (a >= 0 && a < numJoints && b >= 0 && b < numJoints, "boneLengths: joint index out of range");
            lengths.push_back (std::hypot (motion.x (f, a) - motion.x (f, b), motion.y (f, a) - motion.y (f, b)));
        }
    return lengths;
}

std::vector<float> boneLengths (const Motion& motion)
{
    return boneLengths (motion, std::vector<JointPair> (drawnLimbs.begin(), drawnLimbs.end()));
}

namespace
{
/** Each limb's mean over frames of per-frame lengths laid out frames x limbs (as boneLengths returns them). */
std::vector<double> meanLengths (const std::vector<float>& lengths, std::size_t limbs, int frames)
{
    std::vector<double> mean (limbs, 0.0);
    for (std::size_t i = 0; i < lengths.size(); ++i)
        mean[i % limbs] += lengths[i] / double (std::max (1, frames));
    return mean;
}
} // namespace

Plausibility plausibility (const Motion& motion, double tolerance)
{
    checkMotion (motion, "plausibility");
    Plausibility p;
    p.frames = motion.frames;
    const auto lengths = boneLengths (motion);
    const std::size_t limbs = drawnLimbs.size();
    const auto mean = meanLengths (lengths, limbs, motion.frames);
    for (int f = 0; f < motion.frames; ++f)
    {
        bool outside = false, stretched = false;
        for (int j = 0; j < numJoints; ++j)
            outside = outside
                      || ! (motion.x (f, j) >= 0.0f && motion.x (f, j) <= 1.0f && motion.y (f, j) >= 0.0f
                            && motion.y (f, j) <= 1.0f);
        for (std::size_t b = 0; b < limbs; ++b)
        {
            const double stretch =
                mean[b] > 0.0 ? std::abs (lengths[std::size_t (f) * limbs + b] / mean[b] - 1.0) : 0.0;
            p.maxStretch = std::max (p.maxStretch, stretch);
            stretched = stretched || stretch > tolerance;
        }
        p.framesOutside += outside ? 1 : 0;
        p.framesStretched += stretched ? 1 : 0;
    }
    return p;
}

Motion keepLimbLengths (const Motion& motion)
{
    const std::vector<JointPair> limbs (heldLimbs.begin(), heldLimbs.end());
    const auto lengths = boneLengths (motion, limbs);
    const auto mean = meanLengths (lengths, limbs.size(), motion.frames);
    Motion out = motion;
    for (int f = 0; f < motion.frames; ++f)
        for (std::size_t b = 0; b < limbs.size(); ++b)
        {
            const auto [parent, child] = limbs[b];
            const double dx = motion.x (f, child) - motion.x (f, parent),
                         dy = motion.y (f, child) - motion.y (f, parent);
            const double length = lengths[std::size_t (f) * limbs.size() + b],
                         scale = length > 0.0 ? mean[b] / length : 1.0;
            out.xy[std::size_t (f * numJoints + child) * 2] = float (out.x (f, parent) + scale * dx);
            out.xy[std::size_t (f * numJoints + child) * 2 + 1] = float (out.y (f, parent) + scale * dy);
        }
    return out;
}

std::vector<float> meanPose (const Motion& motion)
{
    checkMotion (motion, "meanPose");
    check (motion.frames > 0, "meanPose: empty motion");
    std::vector<float> pose (stride);
    for (int j = 0; j < numJoints; ++j)
        for (int axis = 0; axis < 2; ++axis)
            pose[std::size_t (j * 2 + axis)] = float (meanOver (motion, j, axis));
    return pose;
}

} // namespace ictus::skeleton
