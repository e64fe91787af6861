#include "ExporterTestSupport.h"
#include "GltfExporter.h"
#include "TestMotion.h"
#include "ictus/Error.h"
#include "data/Skeleton.h"

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <functional>

using namespace ictus;

namespace
{
tinygltf::Model load (const std::string& path)
{
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string error, warning;
    const bool binary = path.size() > 4 && path.substr (path.size() - 4) == ".glb";
    const bool ok = binary ? loader.LoadBinaryFromFile (&model, &error, &warning, path)
                           : loader.LoadASCIIFromFile (&model, &error, &warning, path);
    EXPECT_TRUE (ok) << error;
    EXPECT_TRUE (warning.empty()) << warning;
    return model;
}

const float* floatsOf (const tinygltf::Model& model, int accessor)
{
    const auto& a = model.accessors[std::size_t (accessor)];
    const auto& view = model.bufferViews[std::size_t (a.bufferView)];
    return reinterpret_cast<const float*> (model.buffers[std::size_t (view.buffer)].data.data() + view.byteOffset
                                           + a.byteOffset);
}

int nodeNamed (const tinygltf::Model& model, const std::string& name)
{
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
        if (model.nodes[i].name == name)
            return int (i);
    ADD_FAILURE() << "no node named " << name;
    return 0;
}

/** Every node's global transform at keyframe k, by forward kinematics over the file's own hierarchy and tracks. */
std::vector<glm::dmat4> globalMatrices (const tinygltf::Model& model, int k)
{
    const std::size_t n = model.nodes.size();
    std::vector<glm::dvec3> t (n, glm::dvec3 (0));
    std::vector<glm::dquat> r (n, glm::dquat (1, 0, 0, 0));
    std::vector<int> parent (n, -1);
    for (std::size_t i = 0; i < n; ++i)
    {
        const auto& node = model.nodes[i];
        if (node.translation.size() == 3)
            t[i] = { node.translation[0], node.translation[1], node.translation[2] };
        if (node.rotation.size() == 4)
            r[i] = glm::dquat (node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
        for (int c : node.children)
            parent[std::size_t (c)] = int (i);
    }
    const auto& animation = model.animations.at (0);
    for (const auto& channel : animation.channels)
    {
        const float* out = floatsOf (model, animation.samplers[std::size_t (channel.sampler)].output);
        const auto node = std::size_t (channel.target_node);
        if (channel.target_path == "translation")
            t[node] = { out[3 * k], out[3 * k + 1], out[3 * k + 2] };
        else if (channel.target_path == "rotation")
            r[node] = glm::dquat (out[4 * k + 3], out[4 * k], out[4 * k + 1], out[4 * k + 2]);
    }
    std::vector<glm::dmat4> global (n);
    std::function<glm::dmat4 (std::size_t)> matrixOf = [&] (std::size_t i)
    {
        const glm::dmat4 local = glm::translate (glm::dmat4 (1), t[i]) * glm::mat4_cast (r[i]);
        return parent[i] < 0 ? local : matrixOf (std::size_t (parent[i])) * local;
    };
    for (std::size_t i = 0; i < n; ++i)
        global[i] = matrixOf (i);
    return global;
}

/** Every node's global position at keyframe k. */
std::vector<glm::dvec3> globalPositions (const tinygltf::Model& model, int k)
{
    std::vector<glm::dvec3> positions;
    for (const auto& m : globalMatrices (model, k))
        positions.push_back (glm::dvec3 (m[3]));
    return positions;
}

/** The largest distance, over the given frames and the 13 keypoints, between a named node and the keypoint. */
double worstError (const tinygltf::Model& model, const Motion& motion, const std::vector<int>& frames,
                   const std::string& prefix)
{
    double worst = 0;
    for (int k : frames)
    {
        const auto positions = globalPositions (model, k);
        for (int j = 0; j < layout::joints; ++j)
        {
            double x, y;
            gltfPosition ({}, motion.x (k, j), motion.y (k, j), x, y);
            const glm::dvec3 p =
                positions[std::size_t (nodeNamed (model, prefix + skeleton::jointNames[std::size_t (j)]))];
            worst = std::max (worst, glm::length (p - glm::dvec3 (x, y, 0)));
        }
    }
    return worst;
}

Motion jitteredMotion (int frames)
{
    Motion motion = test::conductingMotion (frames);
    for (int f = 0; f < frames; ++f)
        for (int c = 0; c < 2; ++c)
            motion.xy[(std::size_t (f) * layout::joints + skeleton::leftWrist) * 2 + std::size_t (c)] +=
                0.004f * float (std::sin (1.7 * f + c));
    return motion;
}
} // namespace

TEST (Gltf, AnimatedJointsReproduceKeypointsWhenBonesKeepTheirLength)
{
    const std::string path = test::tempDir ("gltf-joints") + "/conductor.glb";
    const Motion motion = test::conductingMotion (300);
    exportGltf (path, motion);
    const tinygltf::Model model = load (path);
    const double jointError = worstError (model, motion, { 0, 1, 37, 150, 299 }, "");
    const double markerError = worstError (model, motion, { 0, 1, 37, 150, 299 }, "marker_");
    std::printf ("glTF joints vs keypoints: worst %.3g m; markers: worst %.3g m\n", jointError, markerError);
    EXPECT_LT (jointError, 2e-5) << "joints must land on the keypoints within 0.02 mm when every bone keeps its length";
    EXPECT_LT (markerError, 1e-6) << "markers sit at the exact keypoints (float precision)";
}

TEST (Gltf, JointsLandOnTheKeypointsWhereBonesChangeLengthAndSteadyBonesGetNoTranslationTrack)
{
    const std::string dir = test::tempDir ("gltf-jitter");
    const Motion jittered = jitteredMotion (200), steady = test::conductingMotion (200);
    exportGltf (dir + "/jittered.glb", jittered);
    exportGltf (dir + "/steady.glb", steady);
    const tinygltf::Model model = load (dir + "/jittered.glb"), steadyModel = load (dir + "/steady.glb");
    const double error = worstError (model, jittered, { 0, 3, 50, 120, 199 }, "");
    std::printf ("glTF joints vs jittered keypoints: worst %.3g m\n", error);
    EXPECT_LT (error, 2e-5) << "the wrist's bone follows its length: the joint lands on the jittered keypoint";
    const auto tracked = [] (const tinygltf::Model& m)
    {
        std::vector<std::string> names;
        for (const auto& channel : m.animations.at (0).channels)
            if (channel.target_path == "translation" && m.nodes[std::size_t (channel.target_node)].name != "hip_centre"
                && m.nodes[std::size_t (channel.target_node)].name.rfind ("marker_", 0) != 0)
                names.push_back (m.nodes[std::size_t (channel.target_node)].name);
        return names;
    };
    EXPECT_EQ (tracked (model), std::vector<std::string> { "left_wrist" }) << "only the jittered bone's child moves";
    EXPECT_TRUE (tracked (steadyModel).empty()) << "bones of constant length keep their rest offsets";
}

TEST (Gltf, TheSkinnedFigureFollowsABoneThatChangesLength)
{
    const std::string path = test::tempDir ("gltf-figure") + "/conductor.glb";
    const Motion motion = jitteredMotion (120);
    exportGltf (path, motion);
    const tinygltf::Model model = load (path);
    const int figure = nodeNamed (model, "conductor_figure"), wrist = nodeNamed (model, "left_wrist");
    const auto& primitive = model.meshes.at (std::size_t (model.nodes[std::size_t (figure)].mesh)).primitives.at (0);
    const float* positions = floatsOf (model, primitive.attributes.at ("POSITION"));
    const auto& joints = model.accessors[std::size_t (primitive.attributes.at ("JOINTS_0"))];
    const auto& view = model.bufferViews[std::size_t (joints.bufferView)];
    const auto* jointOf = model.buffers[0].data.data() + view.byteOffset + joints.byteOffset;
    const float* inverseBind = floatsOf (model, model.skins[0].inverseBindMatrices);
    double worst = 0;
    int onWrist = 0;
    for (int k : { 0, 31, 77, 119 })
    {
        const auto global = globalMatrices (model, k);
        glm::dvec3 sum (0);
        onWrist = 0;
        for (std::size_t v = 0; v < joints.count; ++v)
            if (jointOf[4 * v] == wrist)
            {
                glm::dmat4 ibm;
                for (int c = 0; c < 16; ++c)
                    ibm[c / 4][c % 4] = inverseBind[16 * wrist + c];
                sum += glm::dvec3 (global[std::size_t (wrist)] * ibm
                                   * glm::dvec4 (positions[3 * v], positions[3 * v + 1], positions[3 * v + 2], 1.0));
                ++onWrist;
            }
        ASSERT_GT (onWrist, 0) << "the forearm's wrist end is skinned to the wrist";
        worst = std::max (worst, glm::length (sum / double (onWrist) - glm::dvec3 (global[std::size_t (wrist)][3])));
    }
    EXPECT_LT (worst, 1e-5) << "the forearm's wrist end is centred on the wrist joint as the forearm's length changes";
}

TEST (Gltf, EveryTakeHasTheSameRestDirectionsSoOneTakesRotationsPlayOnAnothersArmature)
{
    const std::string dir = test::tempDir ("gltf-rest");
    Motion other = jitteredMotion (150);
    for (int f = 0; f < other.frames; ++f) // another camera, another pose: moved, larger, the arm raised
        for (int j = 0; j < layout::joints; ++j)
        {
            float* p = other.xy.data() + (std::size_t (f) * layout::joints + std::size_t (j)) * 2;
            p[0] = 0.45f + 1.2f * (p[0] - 0.5f), p[1] = 0.7f + 1.2f * (p[1] - 0.75f) - (j == 9 ? 0.05f : 0.0f);
        }
    exportGltf (dir + "/a.glb", test::conductingMotion (90));
    exportGltf (dir + "/b.glb", other);
    const tinygltf::Model a = load (dir + "/a.glb"), b = load (dir + "/b.glb");
    int compared = 0;
    for (std::size_t i = 1; i < a.nodes.size() && a.nodes[i].name != "conductor_figure"; ++i)
    {
        const auto& ta = a.nodes[i].translation;
        const auto& tb = b.nodes[i].translation;
        ASSERT_EQ (a.nodes[i].name, b.nodes[i].name);
        const double la = std::hypot (ta[0], ta[1]), lb = std::hypot (tb[0], tb[1]);
        if (la < 1e-9 || lb < 1e-9)
            continue;
        EXPECT_NEAR ((ta[0] * tb[0] + ta[1] * tb[1]) / (la * lb), 1.0, 1e-9) << a.nodes[i].name << ": rest direction";
        EXPECT_GT (std::abs (la - lb), 1e-4) << a.nodes[i].name << ": each take keeps its own bone lengths";
        ++compared;
    }
    EXPECT_GE (compared, 12);
    EXPECT_LT (worstError (b, other, { 0, 77, 149 }, ""), 2e-5) << "and the joints still land on the keypoints";
}

TEST (Gltf, FileHoldsAnArmatureSkinMeshAndOneLinearAnimationInSeconds)
{
    const std::string path = test::tempDir ("gltf-structure") + "/conductor.glb";
    const Motion motion = test::conductingMotion (91);
    GltfOptions options;
    options.modelId = "ictus-default-1";
    options.sourceAudio = "symphony.wav";
    options.startSeconds = 12.5;
    options.beatSeconds = { 0.5, 1.25, 1.75 };
    exportGltf (path, motion, options);
    const tinygltf::Model model = load (path);
    ASSERT_EQ (model.animations.size(), 1u);
    ASSERT_EQ (model.skins.size(), 1u);
    for (const auto& sampler : model.animations[0].samplers)
    {
        EXPECT_EQ (sampler.interpolation, "LINEAR");
        const auto& input = model.accessors[std::size_t (sampler.input)];
        EXPECT_EQ (input.count, 91u);
        EXPECT_NEAR (input.maxValues.at (0), 3.0, 1e-6) << "91 frames at 30 fps last 3 s";
        EXPECT_NEAR (floatsOf (model, sampler.input)[30], 1.0, 1e-6);
    }
    for (const char* name : skeleton::jointNames)
        nodeNamed (model, name);
    const auto& skin = model.skins[0];
    const float* inverseBind = floatsOf (model, skin.inverseBindMatrices);
    std::vector<int> parent (model.nodes.size(), -1);
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
        for (int c : model.nodes[i].children)
            parent[std::size_t (c)] = int (i);
    for (std::size_t j = 0; j < skin.joints.size(); ++j)
    {
        glm::dvec3 rest (0);
        for (int i = skin.joints[j]; i >= 0; i = parent[std::size_t (i)])
        {
            const auto& node = model.nodes[std::size_t (i)];
            EXPECT_TRUE (node.rotation.empty()) << "rest rotations are identity";
            rest += glm::dvec3 (node.translation[0], node.translation[1], node.translation[2]);
        }
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR (inverseBind[16 * j + 12 + std::size_t (c)], -rest[c], 1e-6)
                << "inverse bind = inverse rest transform";
    }
    EXPECT_EQ (model.asset.extras.Get ("model_id").Get<std::string>(), "ictus-default-1");
    EXPECT_EQ (model.asset.extras.Get ("source_audio").Get<std::string>(), "symphony.wav");
    EXPECT_NEAR (model.asset.extras.Get ("start_seconds").GetNumberAsDouble(), 12.5, 1e-12);
    const auto& beats = model.asset.extras.Get ("beat_seconds");
    ASSERT_TRUE (beats.IsArray());
    ASSERT_EQ (beats.ArrayLen(), 3u);
    EXPECT_NEAR (beats.Get (2).GetNumberAsDouble(), 1.75, 1e-12);
    EXPECT_EQ (model.asset.generator.rfind ("Ictus ", 0), 0u) << model.asset.generator;
    EXPECT_GT (model.asset.generator.size(), 6u) << "with the version";
    EXPECT_EQ (model.meshes.size(), 2u) << "the skinned figure and the marker";
    ASSERT_EQ (model.scenes.at (0).nodes.size(), 3u) << "the armature, the figure and the markers' group";
    const auto& group = model.nodes[std::size_t (model.scenes[0].nodes[2])];
    EXPECT_EQ (group.name, "keypoint_markers");
    EXPECT_EQ (group.children.size(), std::size_t (layout::joints));

    exportGltf (path, motion); // no model or audio named: the fields are left out, not written empty
    const tinygltf::Model bare = load (path);
    EXPECT_FALSE (bare.asset.extras.Has ("model_id"));
    EXPECT_FALSE (bare.asset.extras.Has ("source_audio"));
    EXPECT_FALSE (bare.asset.extras.Has ("beat_seconds"));
}

TEST (Gltf, EveryExportPassesTheKhronosValidatorWithoutErrorsOrWarnings)
{
    if (! test::gltfValidatorAvailable())
        GTEST_SKIP() << "node or scripts/npm/node_modules/gltf-validator missing: run scripts/setup.sh";
    const std::string dir = test::tempDir ("gltf-validator");
    const Motion motion = test::conductingMotion (120);
    for (const char* name : { "a.glb", "b.gltf", "with space.gltf" })
        for (bool markers : { true, false })
        {
            const std::string path = dir + "/" + (markers ? "m-" : "") + name;
            GltfOptions options;
            options.markers = markers;
            exportGltf (path, motion, options);
            std::string output;
            EXPECT_EQ (test::runGltfValidator (path, output), 0) << path << "\n" << output;
            std::printf ("%s: %s", path.c_str(), output.c_str());
        }
    exportGltf (dir + "/one-frame.glb", test::conductingMotion (1));
    std::string output;
    EXPECT_EQ (test::runGltfValidator (dir + "/one-frame.glb", output), 0) << output;
}

TEST (Gltf, TextFormatWritesABinFileBesideAndLoadsBack)
{
    const std::string dir = test::tempDir ("gltf-text");
    const Motion motion = test::conductingMotion (60);
    exportGltf (dir + "/piece.gltf", motion);
    EXPECT_TRUE (test::exists (dir + "/piece.bin"));
    EXPECT_EQ (test::entriesIn (dir), 2);
    const tinygltf::Model model = load (dir + "/piece.gltf");
    EXPECT_LT (worstError (model, motion, { 0, 59 }, ""), 2e-5);
}

TEST (Gltf, BadInputThrowsAndLeavesNoFile)
{
    const std::string dir = test::tempDir ("gltf-bad");
    Motion empty;
    EXPECT_THROW (exportGltf (dir + "/empty.glb", empty), Error);
    Motion nan = test::conductingMotion (10);
    nan.xy[57] = std::nanf ("");
    try
    {
        exportGltf (dir + "/nan.glb", nan);
        ADD_FAILURE() << "NaN accepted";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("non-finite"), std::string::npos) << e.what();
    }
    EXPECT_THROW (exportGltf (dir + "/piece.fbx", test::conductingMotion (10)), Error);
    EXPECT_THROW (exportGltf ("/nonexistent-folder/x.glb", test::conductingMotion (10)), Error);
    EXPECT_THROW (exportGltf (dir + "/nonexistent-folder/x.gltf", test::conductingMotion (10)), Error);
    EXPECT_EQ (test::entriesIn (dir), 0);
}

TEST (Gltf, ReportsProgressAndCancelsWithoutLeavingAFile)
{
    const std::string dir = test::tempDir ("gltf-cancel");
    const Motion motion = test::conductingMotion (20000);
    std::vector<double> seen;
    ExportControl control;
    control.progress = [&] (double f) { seen.push_back (f); };
    exportGltf (dir + "/done.glb", motion, {}, control);
    ASSERT_FALSE (seen.empty());
    EXPECT_TRUE (std::is_sorted (seen.begin(), seen.end()));
    EXPECT_DOUBLE_EQ (seen.back(), 1.0);
    std::atomic<bool> stop { false };
    control.cancel = &stop;
    control.progress = [&] (double f) { stop = f > 0.3; };
    EXPECT_THROW (exportGltf (dir + "/cancelled.gltf", motion, {}, control), Error);
    EXPECT_EQ (test::entriesIn (dir), 1) << "only done.glb";
}
