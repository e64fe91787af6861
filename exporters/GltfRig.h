#pragma once

#include "ictus/Types.h"

#include <array>
#include <vector>

/** The armature the glTF exporter writes, computed from 2D keypoints (internal to the exporters and their tests). */
namespace ictus::gltfrig
{

/** Points the rig is built on: the 13 keypoints, then the hip centre and the neck (the shoulders' midpoint). */
constexpr int hipCentrePoint = 13;
constexpr int neckPoint = 14;
constexpr int numPoints = 15;

/** A position in the glTF scene's XY plane, metres. */
struct Vec2
{
    double x = 0, y = 0;
};

/** Maps ConductorMotion100 coordinates to metres, Y up, hip centre at (0, hipHeight). */
struct MetreMap
{
    double scale = 2.0;     ///< metres per unit: a 0.2 shoulder width becomes 0.4 m
    double hipHeight = 1.0; ///< metres above the ground of the mean hip centre

    /** One point in metres. */
    Vec2 map (double x, double y) const { return { (x - 0.5) * scale, (0.75 - y) * scale + hipHeight }; }
};

/** One node of the armature. An aiming node rotates (about Z) so that the bone aimFrom -> aimTo points as in the
    frame; a child placed along that bone moves along it (a translation track) where the bone's length changes. */
struct RigNode
{
    const char* name;
    int parent; ///< node index, -1 for the root
    int point;  ///< the rig point the node sits at
    int aimFrom = -1, aimTo = -1;

    /** True when the node carries an animated rotation. */
    bool aims() const { return aimFrom >= 0; }
};

/** The armature: hip_centre -> spine -> neck -> head -> nose -> eyes -> ears; neck -> shoulders -> elbows -> wrists;
    hip_centre -> pelvis -> hips. Joints are named after the COCO keypoints. */
extern const std::array<RigNode, 21> nodes;

/** The rest pose: the same bone directions in every take (ConductorMotion100's mean pose), the take's lengths. */
struct Rig
{
    std::vector<Vec2> rest;          ///< per node, global rest position (rest rotations are identity)
    std::vector<double> restAngle;   ///< per node, the rest angle of its aimed bone (the mean pose's), radians
    std::vector<int> rotationParent; ///< per node, the nearest aiming node above it, -1 if none
    std::vector<double> restReach;   ///< per node, its signed distance from its parent along the parent's bone
    std::vector<bool> stretches;     ///< per node, whether that distance changes over the take (a translation track)
};

/** A rig point in metres at a frame. */
Vec2 pointAt (const Motion& motion, int frame, int point, const MetreMap& map);

/** The rest pose: mean hip centre, the mean pose's bone directions, the take's median bone lengths. */
Rig buildRig (const Motion& motion, const MetreMap& map);

/** Whether a node sits along its parent's aimed bone (away from the parent's point), so that it can move along it. */
bool alongParent (int node);

/** A node's signed distance from its parent along the parent's bone at a frame (a bar's children: half its length
    either side); 0 for a node at its parent's point. */
double reachAt (const Motion& motion, int frame, int node, const MetreMap& map);

/** A node's local translation at a frame: its reach along the parent's rest direction (rest rotations are
    identity, so the parent's rotation turns it onto the bone as it is in the frame). */
Vec2 localOffsetAt (const Rig& rig, const Motion& motion, int frame, int node, const MetreMap& map);

/** Streams one aiming node's local rotation angle, frame after frame, continuous (unwrapped). */
class RotationTrack
{
public:
    /** A track for an aiming node. */
    RotationTrack (const Rig& rig, int node, const MetreMap& map);

    /** The local angle at the next frame (call with frames 0, 1, 2 ... in order). */
    double next (const Motion& motion, int frame);

private:
    double globalAngle (const Motion& motion, int frame, int node, double& previous) const;

    const Rig& rig;
    MetreMap map;
    int node;
    double previousOwn, previousParent, previousLocal = 0;
    bool first = true;
};

} // namespace ictus::gltfrig
