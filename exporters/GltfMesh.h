#pragma once

#include "GltfRig.h"

#include <cstdint>
#include <vector>

/** The simple figure the glTF exporter skins to its armature (internal). */
namespace ictus::gltfrig
{

/** Non-interleaved vertex data of one triangle mesh. */
struct MeshData
{
    std::vector<float> positions;     ///< x, y, z per vertex
    std::vector<float> normals;       ///< unit normals, x, y, z per vertex
    std::vector<std::uint8_t> joints; ///< 4 joint indices per vertex (skinned meshes)
    std::vector<float> weights;       ///< 4 weights per vertex (skinned meshes)
    std::vector<std::uint16_t> indices;

    /** The number of vertices. */
    std::size_t vertices() const { return positions.size() / 3; }
};

/** The figure in its rest pose: a tube per drawn limb (each end skinned to the node that carries it) and a head
    sphere. Joint indices are rig node indices. */
MeshData buildFigure (const Rig& rig);

/** A small octahedron (flat normals) for the keypoint markers. */
MeshData buildMarker (double size);

} // namespace ictus::gltfrig
