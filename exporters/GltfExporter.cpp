#include "GltfExporter.h"

#include "GltfBinary.h"
#include "GltfMesh.h"
#include "GltfRig.h"
#include "core/AtomicFile.h"
#include "ictus/Error.h"
#include "data/Skeleton.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <cmath>
#include <sstream>

namespace ictus
{

using namespace gltfrig;

namespace
{
constexpr int chunkFrames = 4096;
constexpr int arrayBuffer = 34962, elementArrayBuffer = 34963;

/** Everything the exporter builds before writing: the glTF document (without buffers) and the buffer's plan. */
struct Document
{
    tinygltf::Model model;
    BufferPlan plan;
};

MetreMap metreMap (const GltfOptions& options)
{
    check (options.shoulderWidth > 0, "glTF export: the shoulder width must be positive");
    return { options.shoulderWidth / skeleton::normalization::shoulderWidth, options.hipHeight };
}

int addView (Document& doc, std::size_t offset, std::size_t length, int target = 0)
{
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = length;
    view.target = target;
    doc.model.bufferViews.push_back (view);
    return int (doc.model.bufferViews.size() - 1);
}

int addAccessor (Document& doc, int view, int componentType, std::size_t count, int type, std::vector<double> min = {},
                 std::vector<double> max = {})
{
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = componentType;
    accessor.count = count;
    accessor.type = type;
    accessor.minValues = std::move (min);
    accessor.maxValues = std::move (max);
    doc.model.accessors.push_back (accessor);
    return int (doc.model.accessors.size() - 1);
}

template<typename T>
int addStatic (Document& doc, const std::vector<T>& values, int componentType, int type, int components, int target,
               std::vector<double> min = {}, std::vector<double> max = {})
{
    const std::size_t offset = doc.plan.addCopy (values);
    const int view = addView (doc, offset, values.size() * sizeof (T), target);
    return addAccessor (doc, view, componentType, values.size() / std::size_t (components), type, std::move (min),
                        std::move (max));
}

/** Adds a float stream of frames x components written chunk by chunk by fill (frame range -> floats). */
int addStream (Document& doc, const Motion& motion, int type, int components,
               std::function<void (int first, int count, float* out)> fill, const ExportControl& control,
               const std::string& path)
{
    const std::size_t length = std::size_t (motion.frames) * std::size_t (components) * sizeof (float);
    const std::size_t offset = doc.plan.add (
        length,
        [&motion, components, fill, &control, path] (FileSink& sink)
        {
            std::vector<float> chunk (std::size_t (chunkFrames) * std::size_t (components));
            for (int first = 0; first < motion.frames; first += chunkFrames)
            {
                control.throwIfCancelled (path);
                const int count = std::min (chunkFrames, motion.frames - first);
                fill (first, count, chunk.data());
                sink.write (chunk.data(), std::size_t (count) * std::size_t (components) * sizeof (float));
            }
        });
    return addAccessor (doc, addView (doc, offset, length), TINYGLTF_COMPONENT_TYPE_FLOAT, std::size_t (motion.frames),
                        type);
}

void minMax (const std::vector<float>& xyz, std::vector<double>& min, std::vector<double>& max)
{
    min.assign (3, 1e300);
    max.assign (3, -1e300);
    for (std::size_t i = 0; i < xyz.size(); ++i)
    {
        min[i % 3] = std::min (min[i % 3], double (xyz[i]));
        max[i % 3] = std::max (max[i % 3], double (xyz[i]));
    }
}

int addMesh (Document& doc, const MeshData& mesh, int material, const char* name, bool skinned)
{
    std::vector<double> min, max;
    minMax (mesh.positions, min, max);
    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] =
        addStatic (doc, mesh.positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3, arrayBuffer, min, max);
    primitive.attributes["NORMAL"] =
        addStatic (doc, mesh.normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3, arrayBuffer);
    if (skinned)
    {
        primitive.attributes["JOINTS_0"] =
            addStatic (doc, mesh.joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, 4, arrayBuffer);
        primitive.attributes["WEIGHTS_0"] =
            addStatic (doc, mesh.weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4, arrayBuffer);
    }
    primitive.indices = addStatic (doc, mesh.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 1,
                                   elementArrayBuffer);
    primitive.material = material;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh result;
    result.name = name;
    result.primitives.push_back (primitive);
    doc.model.meshes.push_back (result);
    return int (doc.model.meshes.size() - 1);
}

void addMaterial (Document& doc, const char* name, std::vector<double> colour)
{
    tinygltf::Material material;
    material.name = name;
    material.pbrMetallicRoughness.baseColorFactor = std::move (colour);
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 0.8;
    material.doubleSided = true;
    doc.model.materials.push_back (material);
}

/** The armature's nodes (glTF node i = rig node i), the skin and the skinned figure's node. */
void addArmature (Document& doc, const Rig& rig)
{
    std::vector<float> inverseBind;
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
        tinygltf::Node node;
        node.name = nodes[i].name;
        const Vec2 parent = nodes[i].parent >= 0 ? rig.rest[std::size_t (nodes[i].parent)] : Vec2 {};
        node.translation = { rig.rest[i].x - parent.x, rig.rest[i].y - parent.y, 0.0 };
        for (std::size_t c = 0; c < nodes.size(); ++c)
            if (nodes[c].parent == int (i))
                node.children.push_back (int (c));
        doc.model.nodes.push_back (node);
        inverseBind.insert (inverseBind.end(), { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, float (-rig.rest[i].x),
                                                 float (-rig.rest[i].y), 0, 1 });
    }
    tinygltf::Skin skin;
    skin.name = "conductor";
    skin.skeleton = 0;
    for (std::size_t i = 0; i < nodes.size(); ++i)
        skin.joints.push_back (int (i));
    skin.inverseBindMatrices = addStatic (doc, inverseBind, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 16, 0);
    doc.model.skins.push_back (skin);
    tinygltf::Node figure;
    figure.name = "conductor_figure";
    figure.mesh = addMesh (doc, buildFigure (rig), 0, "conductor_figure", true);
    figure.skin = 0;
    doc.model.nodes.push_back (figure);
}

void addChannel (tinygltf::Animation& animation, int input, int output, int node, const char* path)
{
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back (sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = int (animation.samplers.size() - 1);
    channel.target_node = node;
    channel.target_path = path;
    animation.channels.push_back (channel);
}

/** The animation: times, root translation, one rotation per aiming node, marker translations. */
void addAnimation (Document& doc, const Motion& motion, const Rig& rig, const MetreMap& map,
                   const std::vector<int>& markerNodes, const ExportControl& control, const std::string& path)
{
    tinygltf::Animation animation;
    animation.name = "conducting";
    const double last = (motion.frames - 1) / double (layout::motionFps);
    const std::size_t timesOffset =
        doc.plan.add (std::size_t (motion.frames) * sizeof (float),
                      [&motion] (FileSink& sink)
                      {
                          std::vector<float> times (std::size_t (std::min (motion.frames, chunkFrames)));
                          for (int first = 0; first < motion.frames; first += chunkFrames)
                          {
                              const int count = std::min (chunkFrames, motion.frames - first);
                              for (int i = 0; i < count; ++i)
                                  times[std::size_t (i)] = float ((first + i) / double (layout::motionFps));
                              sink.write (times.data(), std::size_t (count) * sizeof (float));
                          }
                      });
    const int input = addAccessor (doc, addView (doc, timesOffset, std::size_t (motion.frames) * sizeof (float)),
                                   TINYGLTF_COMPONENT_TYPE_FLOAT, std::size_t (motion.frames), TINYGLTF_TYPE_SCALAR,
                                   { 0.0 }, { double (float (last)) });
    auto pointStream = [&] (int point)
    {
        return addStream (
            doc, motion, TINYGLTF_TYPE_VEC3, 3,
            [&motion, map, point] (int first, int count, float* out)
            {
                for (int i = 0; i < count; ++i)
                {
                    const Vec2 p = pointAt (motion, first + i, point, map);
                    out[3 * i] = float (p.x), out[3 * i + 1] = float (p.y), out[3 * i + 2] = 0.0f;
                }
            },
            control, path);
    };
    addChannel (animation, input, pointStream (hipCentrePoint), 0, "translation");
    for (std::size_t n = 0; n < nodes.size(); ++n)
    {
        if (! rig.stretches[n])
            continue;
        const int output = addStream (
            doc, motion, TINYGLTF_TYPE_VEC3, 3,
            [&motion, &rig, map, n] (int first, int count, float* out)
            {
                for (int i = 0; i < count; ++i)
                {
                    const Vec2 offset = localOffsetAt (rig, motion, first + i, int (n), map);
                    out[3 * i] = float (offset.x), out[3 * i + 1] = float (offset.y), out[3 * i + 2] = 0.0f;
                }
            },
            control, path);
        addChannel (animation, input, output, int (n), "translation");
    }
    for (std::size_t n = 0; n < nodes.size(); ++n)
    {
        if (! nodes[n].aims())
            continue;
        auto track = std::make_shared<RotationTrack> (rig, int (n), map);
        const int output = addStream (
            doc, motion, TINYGLTF_TYPE_VEC4, 4,
            [&motion, track] (int first, int count, float* out)
            {
                for (int i = 0; i < count; ++i)
                {
                    const double half = 0.5 * track->next (motion, first + i);
                    out[4 * i] = 0.0f, out[4 * i + 1] = 0.0f, out[4 * i + 2] = float (std::sin (half)),
                            out[4 * i + 3] = float (std::cos (half));
                }
            },
            control, path);
        addChannel (animation, input, output, int (n), "rotation");
    }
    for (std::size_t j = 0; j < std::size_t (layout::joints) && j < markerNodes.size(); ++j)
        addChannel (animation, input, pointStream (int (j)), markerNodes[j], "translation");
    doc.model.animations.push_back (animation);
}

/** The 13 marker nodes, children of one "keypoint_markers" node (at the origin) whose index ends the list. */
std::vector<int> addMarkers (Document& doc)
{
    const int mesh = addMesh (doc, buildMarker (0.015), 1, "keypoint_marker", false);
    std::vector<int> indices;
    for (int j = 0; j < layout::joints; ++j)
    {
        tinygltf::Node node;
        node.name = std::string ("marker_") + skeleton::jointNames[std::size_t (j)];
        node.mesh = mesh;
        doc.model.nodes.push_back (node);
        indices.push_back (int (doc.model.nodes.size() - 1));
    }
    tinygltf::Node group;
    group.name = "keypoint_markers";
    group.children = indices;
    doc.model.nodes.push_back (group);
    indices.push_back (int (doc.model.nodes.size() - 1));
    return indices;
}

void addAsset (Document& doc, const Motion& motion, const GltfOptions& options)
{
    doc.model.asset.version = "2.0";
    doc.model.asset.generator = options.generator.empty() ? std::string ("Ictus " ICTUS_VERSION) : options.generator;
    tinygltf::Value::Object extras;
    extras["generator"] = tinygltf::Value (doc.model.asset.generator);
    if (! options.modelId.empty())
        extras["model_id"] = tinygltf::Value (options.modelId);
    if (! options.sourceAudio.empty())
        extras["source_audio"] = tinygltf::Value (options.sourceAudio);
    extras["start_seconds"] = tinygltf::Value (options.startSeconds);
    extras["frames"] = tinygltf::Value (motion.frames);
    extras["fps"] = tinygltf::Value (layout::motionFps);
    if (! options.beatSeconds.empty())
    {
        tinygltf::Value::Array beats;
        for (double t : options.beatSeconds)
            beats.emplace_back (t);
        extras["beat_seconds"] = tinygltf::Value (beats);
    }
    extras["coordinates"] = tinygltf::Value (
        std::string ("metres, Y up, figure in z = 0 facing +z; from ConductorMotion100 (x right, y down)"));
    doc.model.asset.extras = tinygltf::Value (extras);
}

std::string percentEncode (const std::string& name)
{
    static const char* hex = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : name)
    {
        if (std::isalnum (c) || c == '-' || c == '_' || c == '.' || c == '~')
            out += char (c);
        else
            out += { '%', hex[c >> 4], hex[c & 15] };
    }
    return out;
}

/** The document's JSON with the one buffer added (tinygltf writes the rest; the buffer is streamed by us). */
std::string documentJson (const Document& doc, const std::string& binUri)
{
    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    writer.WriteGltfSceneToStream (&doc.model, stream, false, false);
    nlohmann::json json = nlohmann::json::parse (stream.str());
    nlohmann::json buffer = { { "byteLength", doc.plan.size() } };
    if (! binUri.empty())
        buffer["uri"] = binUri;
    json["buffers"] = nlohmann::json::array ({ buffer });
    return json.dump (binUri.empty() ? -1 : 1);
}
} // namespace

void gltfPosition (const GltfOptions& options, double x, double y, double& outX, double& outY)
{
    const Vec2 p = metreMap (options).map (x, y);
    outX = p.x;
    outY = p.y;
}

void exportGltf (const std::string& path, const Motion& motion, const GltfOptions& options,
                 const ExportControl& control)
{
    const std::string ext = lowerExtension (path);
    if (ext != ".glb" && ext != ".gltf")
        throw Error (path, "unknown glTF file type", ".glb or .gltf", ext.empty() ? "no extension" : ext);
    checkExportableMotion (motion, path);
    const MetreMap map = metreMap (options);
    Document doc;
    const Rig rig = buildRig (motion, map);
    addMaterial (doc, "conductor", { 0.0, 0.216, 1.0, 1.0 });
    if (options.markers)
        addMaterial (doc, "marker", { 1.0, 0.022, 0.033, 1.0 });
    addArmature (doc, rig);
    const std::vector<int> markers = options.markers ? addMarkers (doc) : std::vector<int> {};
    addAnimation (doc, motion, rig, map, markers, control, path);
    addAsset (doc, motion, options);
    tinygltf::Scene scene;
    scene.name = "conductor";
    scene.nodes = { 0, int (nodes.size()) };
    if (! markers.empty())
        scene.nodes.push_back (markers.back());
    doc.model.scenes.push_back (scene);
    doc.model.defaultScene = 0;
    check (doc.plan.size() < (std::size_t (1) << 32) - 4096, path + ": motion too long for one glTF buffer (4 GiB)");
    auto progress = [&] (double f) { control.update (f, path); };
    if (ext == ".glb")
    {
        writeFileAtomically (path,
                             [&] (const std::string& temp)
                             {
                                 FileSink sink (temp, path);
                                 writeGlb (sink, documentJson (doc, {}), doc.plan, progress);
                                 sink.close();
                             });
        return;
    }
    const std::string binPath = path.substr (0, path.size() - ext.size()) + ".bin";
    const std::string binName =
        binPath.substr (binPath.find_last_of ('/') == std::string::npos ? 0 : binPath.find_last_of ('/') + 1);
    writeFileAtomically (path,
                         [&] (const std::string& temp)
                         {
                             writeFileAtomically (binPath,
                                                  [&] (const std::string& binTemp)
                                                  {
                                                      FileSink bin (binTemp, binPath);
                                                      doc.plan.write (bin, progress);
                                                      bin.close();
                                                  });
                             FileSink json (temp, path);
                             const std::string text = documentJson (doc, percentEncode (binName));
                             json.write (text.data(), text.size());
                             json.close();
                         });
}

} // namespace ictus
