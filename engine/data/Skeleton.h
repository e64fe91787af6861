#pragma once

#include "ictus/Types.h"

#include <array>
#include <utility>
#include <vector>

/** The ConductorMotion100 skeleton (spec §1, §3.2, §8): torch-free, shared by the engine, exporters, plugin and CLI. */
namespace ictus::skeleton
{

/** The 13 joints: the first 13 COCO keypoints, in dataset order. */
enum Joint : int
{
    nose = 0,
    leftEye,
    rightEye,
    leftEar,
    rightEar,
    leftShoulder,
    rightShoulder,
    leftElbow,
    rightElbow,
    leftWrist,
    rightWrist,
    leftHip,
    rightHip
};

/** The number of joints (layout::joints). */
constexpr int numJoints = layout::joints;

/** A pair of joint indices (an undirected edge, or a drawn limb from -> to). */
using JointPair = std::pair<int, int>;

/** The joint names in dataset order, COCO spelling ("nose", "left_eye", ...). */
constexpr std::array<const char*, numJoints> jointNames {
    "nose",       "left_eye",    "right_eye",  "left_ear",    "right_ear", "left_shoulder", "right_shoulder",
    "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",  "right_hip"
};

/** The ST-GCN graph edges of layout 'ConductorMotionX' (§3.2), undirected, self loops not listed. */
constexpr std::array<JointPair, 14> graphEdges { {
    { 0, 1 },
    { 0, 2 },
    { 1, 3 },
    { 2, 4 }, // head
    { 0, 5 },
    { 0, 6 }, // "fake neck"
    { 5, 6 },
    { 5, 7 },
    { 7, 9 },
    { 6, 8 },
    { 8, 10 }, // upper body
    { 11, 12 },
    { 5, 11 },
    { 6, 12 } // torso
} };

/** The 12 limbs the reference renderer draws (§8), in its drawing order: head 4, arms/shoulders 5, torso 3. */
constexpr std::array<JointPair, 12> drawnLimbs { { { 0, 1 },
                                                   { 0, 2 },
                                                   { 1, 3 },
                                                   { 2, 4 },
                                                   { 5, 6 },
                                                   { 5, 7 },
                                                   { 7, 9 },
                                                   { 6, 8 },
                                                   { 8, 10 },
                                                   { 11, 12 },
                                                   { 5, 11 },
                                                   { 6, 12 } } };

/** The left/right joint pairs (left first), swapped when mirroring. */
constexpr std::array<JointPair, 6> leftRightPairs { { { leftEye, rightEye },
                                                      { leftEar, rightEar },
                                                      { leftShoulder, rightShoulder },
                                                      { leftElbow, rightElbow },
                                                      { leftWrist, rightWrist },
                                                      { leftHip, rightHip } } };

/** For each joint, the joint it becomes in a mirror image (nose stays, left <-> right). */
constexpr std::array<int, numJoints> mirroredJoint { 0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11 };

/** The wrists, whose traces the renderer draws (§8). */
constexpr std::array<int, 2> wrists { leftWrist, rightWrist };

/** The limbs keepLimbLengths holds, parent joint first, parents before children: the arms and the face. */
constexpr std::array<JointPair, 8> heldLimbs { { { leftShoulder, leftElbow },
                                                 { leftElbow, leftWrist },
                                                 { rightShoulder, rightElbow },
                                                 { rightElbow, rightWrist },
                                                 { nose, leftEye },
                                                 { leftEye, leftEar },
                                                 { nose, rightEye },
                                                 { rightEye, rightEar } } };

/** ConductorMotion100's coordinate normalization (§1, VC norm_motion): image convention, y down. */
namespace normalization
{
constexpr double shoulderWidth = 0.2; ///< mean of (left shoulder x - right shoulder x): the conductor faces the camera
constexpr double hipCentreX = 0.5;    ///< mean hip centre x
constexpr double hipCentreY = 0.75;   ///< mean hip centre y (y points down)
} // namespace normalization

/** The joint name for an index; throws ictus::Error when out of range. */
const char* jointName (int joint);

/** The ST-GCN adjacency of §3.2, row-major 13 x 13: A[i][j] = adj[i][j] / deg(j), self loops included. */
std::vector<float> graphAdjacency();

/** The degree (with self loop) of each joint in the ST-GCN graph. */
std::array<int, numJoints> graphDegrees();

/**
 * Normalizes raw pixel keypoints exactly as VC's norm_motion: divide x and y by the frame width, scale so the
 * mean shoulder width (left x - right x) is 0.2, translate so the mean hip centre is (0.5, 0.75).
 * Throws ictus::Error when the motion is empty or its mean shoulder width is not positive (mirrored or degenerate).
 */
Motion normalizeMotion (const Motion& pixels, double frameWidth);

/** Mirrors motion left-right: x -> 2 * axisX - x and every left/right joint pair swapped (axisX 0.5 keeps the hip
 * centre). */
Motion mirrorMotion (const Motion& motion, double axisX = normalization::hipCentreX);

/** Per-frame lengths of the given limbs, row-major frames x limbs.size(). */
std::vector<float> boneLengths (const Motion& motion, const std::vector<JointPair>& limbs);

/** Per-frame lengths of the 12 drawn limbs, row-major frames x 12. */
std::vector<float> boneLengths (const Motion& motion);

/** How plausible a motion is as a picture of a person (issue 6's bar: no frame outside the image, no bone
    stretched). */
struct Plausibility
{
    int frames = 0;
    int framesOutside = 0; ///< frames with a keypoint outside the unit square [0, 1] x [0, 1]
    int framesStretched =
        0; ///< frames with a drawn limb longer or shorter than its mean length by more than the tolerance
    double maxStretch = 0.0; ///< the largest |length / mean length - 1| of any drawn limb in any frame
};

/** The plausibility checks of one motion; tolerance is the allowed relative departure from each limb's mean length. */
Plausibility plausibility (const Motion& motion, double tolerance = 0.1);

/**
 * The picture a rigid rig gives (the glTF export animates one): every limb of heldLimbs gets its mean length over
 * the clip in every frame, each child joint placed along the limb's own direction from its (already placed) parent,
 * so a wrist follows its elbow. The torso's keypoints (shoulders, hips) and the nose are kept as they are; a limb of
 * zero length keeps its offset.
 */
Motion keepLimbLengths (const Motion& motion);

/** The per-joint mean over frames, as one frame of 13 x (x, y) (the mean pose). */
std::vector<float> meanPose (const Motion& motion);

/** Checks that a Motion's buffer matches its frame count (frames x 13 x 2); throws ictus::Error when not. */
void checkMotion (const Motion& motion, const char* what);

} // namespace ictus::skeleton
