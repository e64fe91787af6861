#pragma once

#include "ExportControl.h"
#include "ictus/Types.h"

#include <string>
#include <vector>

namespace ictus
{

/** Options of the glTF export. */
struct GltfOptions
{
    std::string generator;     ///< asset.generator and asset.extras.generator (empty: "Ictus <version>")
    std::string modelId;       ///< asset.extras.model_id (the checkpoint that made the motion; left out when empty)
    std::string sourceAudio;   ///< asset.extras.source_audio (the music's file name; left out when empty)
    double startSeconds = 0.0; ///< asset.extras.start_seconds: where in the music the motion's time 0 is
    std::vector<double> beatSeconds; ///< asset.extras.beat_seconds: the beats the motion follows, in its own time
    bool markers = true;             ///< also write 13 marker nodes with translation tracks at the exact keypoints
    double shoulderWidth = 0.4;      ///< metres the dataset's 0.2 shoulder width becomes (scale = this / 0.2)
    double hipHeight = 1.0;          ///< metres above the origin of the mean hip centre
};

/**
 * Writes motion as glTF 2.0: ".glb" (binary) or ".gltf" (JSON, with "<stem>.bin" beside it), chosen by the path's
 * extension. The scene holds an armature rooted at the hip centre (joints named after the COCO keypoints), a skin,
 * a skinned figure (tubes for the limbs, a sphere for the head) and one animation, "conducting": root translation,
 * a rotation (about Z) per bone and a translation for each joint whose bone changes length, 30 keyframes a second,
 * LINEAR, so that every joint is at its keypoint in every frame. The rest pose has ConductorMotion100's mean pose's
 * bone directions in every take (a take's rotations play on another's armature) and the take's median lengths.
 * Optionally 13 marker nodes at the exact keypoints, under one "keypoint_markers" node. Metres, Y up, the figure in
 * the z = 0 plane facing +z. Buffers are streamed
 * to disk, so an hour of motion costs little memory. Bad input throws ictus::Error and leaves no file behind;
 * the export reports progress and can be cancelled through `control`.
 */
void exportGltf (const std::string& path, const Motion& motion, const GltfOptions& options = {},
                 const ExportControl& control = {});

/** Where exportGltf puts a ConductorMotion100 point (x, y) in the scene, metres: {X, Y}, Z = 0. */
void gltfPosition (const GltfOptions& options, double x, double y, double& outX, double& outY);

} // namespace ictus
