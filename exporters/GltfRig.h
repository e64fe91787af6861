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
    frame; its children keep the rest offsets, so bone lengths stay at their median. */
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

/** The rest pose and constant bone data measured over a piece. */
struct Rig
{
    std::vector<Vec2> rest;          ///< per node, global rest position (rest rotations are identity)
    std::vector<double> restAngle;   ///< per node, the rest angle of its aimed bone (circular mean), radians
    std::vector<int> rotationParent; ///< per node, the nearest aiming node above it, -1 if none
};

/** A rig point in metres at a frame. */
Vec2 pointAt (const Motion& motion, int frame, int point, const MetreMap& map);

/** The rest pose: mean hip centre, mean bone directions, median bone lengths. */
Rig buildRig (const Motion& motion, const MetreMap& map);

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
