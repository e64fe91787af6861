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

/** Every node's global position at keyframe k, by forward kinematics over the file's own hierarchy and tracks. */
std::vector<glm::dvec3> globalPositions (const tinygltf::Model& model, int k)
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
    std::vector<glm::dvec3> positions;
    for (std::size_t i = 0; i < n; ++i)
        positions.push_back (glm::dvec3 (matrixOf (i)[3]));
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

TEST (Gltf, BoneLengthsAreHeldAtTheMedianWhenKeypointsJitter)
{
    const std::string path = test::tempDir ("gltf-jitter") + "/conductor.glb";
    const Motion motion = jitteredMotion (200);
    exportGltf (path, motion);
    const tinygltf::Model model = load (path);
    const int elbow = nodeNamed (model, "left_elbow"), wrist = nodeNamed (model, "left_wrist");
    double minLength = 1e9, maxLength = 0, worstOther = 0;
    for (int k = 0; k < 200; k += 7)
    {
        const auto p = globalPositions (model, k);
        const double length = glm::length (p[std::size_t (wrist)] - p[std::size_t (elbow)]);
        minLength = std::min (minLength, length);
        maxLength = std::max (maxLength, length);
        double x, y;
        gltfPosition ({}, motion.x (k, skeleton::rightWrist), motion.y (k, skeleton::rightWrist), x, y);
        worstOther = std::max (worstOther,
                               glm::length (p[std::size_t (nodeNamed (model, "right_wrist"))] - glm::dvec3 (x, y, 0)));
    }
    EXPECT_LT (maxLength - minLength, 1e-5) << "the forearm's length is constant in the rig";
    EXPECT_LT (worstOther, 2e-5) << "joints whose bones do not jitter still land on their keypoints";
    EXPECT_LT (worstError (model, motion, { 3, 50, 120 }, ""), 2 * 0.004 * 2 * std::sqrt (2.0) + 2e-5)
        << "the jittered wrist is off by at most its jitter (scaled to metres)";
}

TEST (Gltf, FileHoldsAnArmatureSkinMeshAndOneLinearAnimationInSeconds)
{
    const std::string path = test::tempDir ("gltf-structure") + "/conductor.glb";
    const Motion motion = test::conductingMotion (91);
    GltfOptions options;
    options.modelId = "ictus-default-1";
    options.sourceAudio = "symphony.wav";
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
    EXPECT_FALSE (model.asset.generator.empty());
    EXPECT_EQ (model.meshes.size(), 2u) << "the skinned figure and the marker";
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
