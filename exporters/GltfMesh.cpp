#include "GltfMesh.h"

#include <algorithm>
#include <cmath>

namespace ictus::gltfrig
{

namespace
{
constexpr int sides = 8;
constexpr double limbRadius = 0.025;

struct Limb
{
    int from, to, fromNode, toNode;
};

/** The drawn limbs (§8) with the nodes that carry each end rigidly. An end sits on the joint at its keypoint where
    that joint turns with the limb (the wrists, the hips: nodes that only move along their parent's bone), so the
    figure follows a bone that changes length; elsewhere on the limb's own node (the limb keeps its rest length
    there: the arms' and the face's bones, which `generate` holds at their length by default, and the shoulders). */
constexpr Limb limbs[] = {
    { 0, 1, 12, 12 }, { 0, 2, 15, 15 }, { 1, 3, 13, 13 }, { 2, 4, 16, 16 },   { 5, 6, 3, 3 },   { 5, 7, 4, 4 },
    { 7, 9, 5, 6 },   { 6, 8, 7, 7 },   { 8, 10, 8, 9 },  { 11, 12, 19, 20 }, { 5, 11, 3, 19 }, { 6, 12, 3, 20 },
};

constexpr int headNode = 11; // the nose: the head moves with it, nods that shorten the neck to nose too

Vec2 restPoint (const Rig& rig, int point)
{
    for (std::size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].point == point)
            return rig.rest[i];
    return {};
}

void addVertex (MeshData& mesh, double x, double y, double z, double nx, double ny, double nz, int joint)
{
    mesh.positions.insert (mesh.positions.end(), { float (x), float (y), float (z) });
    const double n = std::sqrt (nx * nx + ny * ny + nz * nz);
    mesh.normals.insert (mesh.normals.end(), { float (nx / n), float (ny / n), float (nz / n) });
    mesh.joints.insert (mesh.joints.end(), { std::uint8_t (joint), 0, 0, 0 });
    mesh.weights.insert (mesh.weights.end(), { 1.0f, 0.0f, 0.0f, 0.0f });
}

void addTube (MeshData& mesh, Vec2 a, Vec2 b, int nodeA, int nodeB)
{
    double dx = b.x - a.x, dy = b.y - a.y;
    const double length = std::hypot (dx, dy);
    if (length < 1e-6)
    {
        dx = 1;
        dy = 0;
    }
    else
    {
        dx /= length;
        dy /= length;
    }
    const auto base = std::uint16_t (mesh.vertices());
    for (int end = 0; end < 2; ++end)
    {
        const Vec2 c = end == 0 ? a : b;
        for (int s = 0; s < sides; ++s)
        {
            const double t = 2 * M_PI * s / sides, u = std::cos (t), v = std::sin (t);
            addVertex (mesh, c.x - dy * u * limbRadius, c.y + dx * u * limbRadius, v * limbRadius, -dy * u, dx * u, v,
                       end == 0 ? nodeA : nodeB);
        }
    }
    for (int s = 0; s < sides; ++s)
    {
        const auto i0 = std::uint16_t (base + s), i1 = std::uint16_t (base + (s + 1) % sides);
        const auto j0 = std::uint16_t (i0 + sides), j1 = std::uint16_t (i1 + sides);
        mesh.indices.insert (mesh.indices.end(), { i0, i1, j0, i1, j1, j0 });
    }
}

void addSphere (MeshData& mesh, Vec2 centre, double radius, int node)
{
    constexpr int rings = 6, segments = 10;
    const auto base = std::uint16_t (mesh.vertices());
    for (int r = 0; r <= rings; ++r)
    {
        const double phi = M_PI * r / rings;
        for (int s = 0; s < segments; ++s)
        {
            const double theta = 2 * M_PI * s / segments;
            const double nx = std::sin (phi) * std::cos (theta), ny = std::cos (phi),
                         nz = std::sin (phi) * std::sin (theta);
            addVertex (mesh, centre.x + radius * nx, centre.y + radius * ny, radius * nz, nx, ny, nz, node);
        }
    }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s)
        {
            const auto a = std::uint16_t (base + r * segments + s),
                       b = std::uint16_t (base + r * segments + (s + 1) % segments);
            const auto c = std::uint16_t (a + segments), d = std::uint16_t (b + segments);
            if (r > 0)
                mesh.indices.insert (mesh.indices.end(), { a, b, c });
            if (r < rings - 1)
                mesh.indices.insert (mesh.indices.end(), { b, d, c });
        }
}
} // namespace

MeshData buildFigure (const Rig& rig)
{
    MeshData mesh;
    for (const Limb& limb : limbs)
        addTube (mesh, restPoint (rig, limb.from), restPoint (rig, limb.to), limb.fromNode, limb.toNode);
    Vec2 centre;
    for (int p = 0; p < 5; ++p)
    {
        centre.x += restPoint (rig, p).x / 5;
        centre.y += restPoint (rig, p).y / 5;
    }
    const Vec2 leftEar = restPoint (rig, 3), rightEar = restPoint (rig, 4);
    const double radius = std::clamp (0.55 * std::hypot (leftEar.x - rightEar.x, leftEar.y - rightEar.y), 0.05, 0.15);
    addSphere (mesh, centre, radius, headNode);
    return mesh;
}

MeshData buildMarker (double size)
{
    MeshData mesh;
    const double axes[6][3] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
    for (int sx = 0; sx < 2; ++sx)
        for (int sy = 2; sy < 4; ++sy)
            for (int sz = 4; sz < 6; ++sz)
            {
                const double *a = axes[sx], *b = axes[sy], *c = axes[sz];
                const double nx = a[0] + b[0] + c[0], ny = a[1] + b[1] + c[1], nz = a[2] + b[2] + c[2];
                const bool flip = (nx * ny * nz) < 0;
                const double* tri[3] = { a, flip ? c : b, flip ? b : c };
                const auto base = std::uint16_t (mesh.vertices());
                for (const double* v : tri)
                {
                    mesh.positions.insert (mesh.positions.end(),
                                           { float (v[0] * size), float (v[1] * size), float (v[2] * size) });
                    const double n = std::sqrt (3.0);
                    mesh.normals.insert (mesh.normals.end(), { float (nx / n), float (ny / n), float (nz / n) });
                }
                mesh.indices.insert (mesh.indices.end(), { base, std::uint16_t (base + 1), std::uint16_t (base + 2) });
            }
    return mesh;
}

} // namespace ictus::gltfrig
