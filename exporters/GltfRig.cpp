#include "GltfRig.h"

#include <algorithm>
#include <cmath>

namespace ictus::gltfrig
{

const std::array<RigNode, 21> nodes { {
    { "hip_centre", -1, hipCentrePoint },
    { "spine", 0, hipCentrePoint, hipCentrePoint, neckPoint },
    { "neck", 1, neckPoint },
    { "shoulders", 2, neckPoint, 6, 5 },
    { "left_shoulder", 3, 5, 5, 7 },
    { "left_elbow", 4, 7, 7, 9 },
    { "left_wrist", 5, 9 },
    { "right_shoulder", 3, 6, 6, 8 },
    { "right_elbow", 7, 8, 8, 10 },
    { "right_wrist", 8, 10 },
    { "head", 2, neckPoint, neckPoint, 0 },
    { "nose", 10, 0 },
    { "left_eye_socket", 11, 0, 0, 1 },
    { "left_eye", 12, 1, 1, 3 },
    { "left_ear", 13, 3 },
    { "right_eye_socket", 11, 0, 0, 2 },
    { "right_eye", 15, 2, 2, 4 },
    { "right_ear", 16, 4 },
    { "pelvis", 0, hipCentrePoint, 12, 11 },
    { "left_hip", 18, 11 },
    { "right_hip", 18, 12 },
} };

namespace
{
constexpr double degenerate = 1e-9;
constexpr double stretchTolerance = 1e-5; // metres: a bone this steady keeps its rest length (no track)

double wrapAngle (double a)
{
    return std::remainder (a, 2 * M_PI);
}

double median (std::vector<double> values)
{
    const auto middle = values.begin() + std::ptrdiff_t (values.size() / 2);
    std::nth_element (values.begin(), middle, values.end());
    return *middle;
}

/** The median length of the bone a -> b over the piece. */
double medianLength (const Motion& motion, int a, int b, const MetreMap& map)
{
    std::vector<double> lengths (std::size_t (motion.frames));
    for (int f = 0; f < motion.frames; ++f)
    {
        const Vec2 pa = pointAt (motion, f, a, map), pb = pointAt (motion, f, b, map);
        lengths[std::size_t (f)] = std::hypot (pb.x - pa.x, pb.y - pa.y);
    }
    return median (lengths);
}

/** The direction of the bone a -> b in ConductorMotion100's mean pose, radians: every take's rest direction. */
double meanPoseAngle (int a, int b, const MetreMap& map)
{
    const Motion pose { 1, { std::begin (datasetMeanPose), std::end (datasetMeanPose) } };
    const Vec2 pa = pointAt (pose, 0, a, map), pb = pointAt (pose, 0, b, map);
    return std::atan2 (pb.y - pa.y, pb.x - pa.x);
}

Vec2 meanPoint (const Motion& motion, int point, const MetreMap& map)
{
    Vec2 sum;
    for (int f = 0; f < motion.frames; ++f)
    {
        const Vec2 p = pointAt (motion, f, point, map);
        sum.x += p.x;
        sum.y += p.y;
    }
    return { sum.x / motion.frames, sum.y / motion.frames };
}

/** A child's signed reach for its parent's bone length: along the bone, or half a bar either side of its centre. */
double reachFor (const RigNode& aim, int childPoint, double length)
{
    if (aim.point != aim.aimFrom)
        return childPoint == aim.aimTo ? length / 2 : -length / 2;
    return length;
}
} // namespace

Vec2 pointAt (const Motion& motion, int frame, int point, const MetreMap& map)
{
    if (point == hipCentrePoint || point == neckPoint)
    {
        const int a = point == hipCentrePoint ? 11 : 5, b = a + 1;
        return map.map (0.5 * (motion.x (frame, a) + motion.x (frame, b)),
                        0.5 * (motion.y (frame, a) + motion.y (frame, b)));
    }
    return map.map (motion.x (frame, point), motion.y (frame, point));
}

bool alongParent (int node)
{
    const RigNode& n = nodes[std::size_t (node)];
    return n.parent >= 0 && nodes[std::size_t (n.parent)].aims() && n.point != nodes[std::size_t (n.parent)].point;
}

double reachAt (const Motion& motion, int frame, int node, const MetreMap& map)
{
    if (! alongParent (node))
        return 0.0;
    const RigNode& aim = nodes[std::size_t (nodes[std::size_t (node)].parent)];
    const Vec2 a = pointAt (motion, frame, aim.aimFrom, map), b = pointAt (motion, frame, aim.aimTo, map);
    return reachFor (aim, nodes[std::size_t (node)].point, std::hypot (b.x - a.x, b.y - a.y));
}

Vec2 localOffsetAt (const Rig& rig, const Motion& motion, int frame, int node, const MetreMap& map)
{
    const int parent = nodes[std::size_t (node)].parent;
    if (! alongParent (node))
        return {};
    const double reach = reachAt (motion, frame, node, map), angle = rig.restAngle[std::size_t (parent)];
    return { reach * std::cos (angle), reach * std::sin (angle) };
}

Rig buildRig (const Motion& motion, const MetreMap& map)
{
    Rig rig;
    rig.rest.resize (nodes.size());
    rig.restAngle.assign (nodes.size(), 0.0);
    rig.rotationParent.assign (nodes.size(), -1);
    rig.restReach.assign (nodes.size(), 0.0);
    rig.stretches.assign (nodes.size(), false);
    std::vector<double> lengths (nodes.size(), 0.0);
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
        const RigNode& node = nodes[i];
        if (node.aims())
        {
            lengths[i] = medianLength (motion, node.aimFrom, node.aimTo, map);
            rig.restAngle[i] = meanPoseAngle (node.aimFrom, node.aimTo, map);
        }
        if (node.parent < 0)
        {
            rig.rest[i] = meanPoint (motion, node.point, map);
            continue;
        }
        const auto parent = std::size_t (node.parent);
        if (alongParent (int (i)))
        {
            rig.restReach[i] = reachFor (nodes[parent], node.point, lengths[parent]);
            for (int f = 0; f < motion.frames && ! rig.stretches[i]; ++f)
                rig.stretches[i] = std::abs (reachAt (motion, f, int (i), map) - rig.restReach[i]) > stretchTolerance;
        }
        const double angle = rig.restAngle[parent];
        rig.rest[i] = { rig.rest[parent].x + rig.restReach[i] * std::cos (angle),
                        rig.rest[parent].y + rig.restReach[i] * std::sin (angle) };
        int above = node.parent;
        while (above >= 0 && ! nodes[std::size_t (above)].aims())
            above = nodes[std::size_t (above)].parent;
        rig.rotationParent[i] = above;
    }
    return rig;
}

RotationTrack::RotationTrack (const Rig& r, int n, const MetreMap& m) : rig (r), map (m), node (n)
{
    previousOwn = rig.restAngle[std::size_t (node)];
    const int parent = rig.rotationParent[std::size_t (node)];
    previousParent = parent >= 0 ? rig.restAngle[std::size_t (parent)] : 0.0;
}

double RotationTrack::globalAngle (const Motion& motion, int frame, int which, double& previous) const
{
    const RigNode& n = nodes[std::size_t (which)];
    const Vec2 a = pointAt (motion, frame, n.aimFrom, map), b = pointAt (motion, frame, n.aimTo, map);
    if (std::hypot (b.x - a.x, b.y - a.y) > degenerate)
        previous = std::atan2 (b.y - a.y, b.x - a.x);
    return previous - rig.restAngle[std::size_t (which)];
}

double RotationTrack::next (const Motion& motion, int frame)
{
    const int parent = rig.rotationParent[std::size_t (node)];
    const double own = globalAngle (motion, frame, node, previousOwn);
    const double above = parent >= 0 ? globalAngle (motion, frame, parent, previousParent) : 0.0;
    const double local = wrapAngle (own - above);
    previousLocal = first ? local : previousLocal + wrapAngle (local - previousLocal);
    first = false;
    return previousLocal;
}

} // namespace ictus::gltfrig
