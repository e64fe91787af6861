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

struct BoneStats
{
    double angle = 0, length = 0;
};

/** The circular mean direction and the median length of the bone a -> b over the piece. */
BoneStats measureBone (const Motion& motion, int a, int b, const MetreMap& map)
{
    std::vector<double> lengths (std::size_t (motion.frames));
    double sumSin = 0, sumCos = 0;
    for (int f = 0; f < motion.frames; ++f)
    {
        const Vec2 pa = pointAt (motion, f, a, map), pb = pointAt (motion, f, b, map);
        const double dx = pb.x - pa.x, dy = pb.y - pa.y, length = std::hypot (dx, dy);
        lengths[std::size_t (f)] = length;
        if (length > degenerate)
        {
            sumSin += dy / length;
            sumCos += dx / length;
        }
    }
    const bool any = std::hypot (sumSin, sumCos) > degenerate;
    return { any ? std::atan2 (sumSin, sumCos) : 0.0, median (lengths) };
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

/** A child's rest position under an aiming parent: along the bone, or half a bar either side of its centre. */
Vec2 restUnder (const RigNode& aim, const Vec2& aimRest, const BoneStats& bone, int childPoint)
{
    const double dx = std::cos (bone.angle), dy = std::sin (bone.angle);
    double reach = bone.length;
    if (aim.point != aim.aimFrom)
        reach = childPoint == aim.aimTo ? bone.length / 2 : -bone.length / 2;
    return { aimRest.x + reach * dx, aimRest.y + reach * dy };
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

Rig buildRig (const Motion& motion, const MetreMap& map)
{
    Rig rig;
    rig.rest.resize (nodes.size());
    rig.restAngle.assign (nodes.size(), 0.0);
    rig.rotationParent.assign (nodes.size(), -1);
    std::vector<BoneStats> bones (nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
        const RigNode& node = nodes[i];
        if (node.aims())
        {
            bones[i] = measureBone (motion, node.aimFrom, node.aimTo, map);
            rig.restAngle[i] = bones[i].angle;
        }
        if (node.parent < 0)
        {
            rig.rest[i] = meanPoint (motion, node.point, map);
            continue;
        }
        const RigNode& parent = nodes[std::size_t (node.parent)];
        const bool moves = parent.aims() && node.point != parent.point;
        rig.rest[i] = moves ? restUnder (parent, rig.rest[std::size_t (node.parent)], bones[std::size_t (node.parent)],
                                         node.point)
                            : rig.rest[std::size_t (node.parent)];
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
