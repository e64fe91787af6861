#include "models/M2SNet.h"

#include "ictus/Error.h"

#include <gtest/gtest.h>

using namespace ictus;

TEST (MotionEncoder, ParameterCountEqualsReferenceIncludingUnusedFcn)
{
    MotionEncoder encoder;
    EXPECT_EQ (parameterCount (*encoder), 78702);
}

TEST (M2SNet, ParameterCountsEqualReference)
{
    M2SNet net;
    EXPECT_EQ (parameterCount (*net), 162287);
    EXPECT_EQ (parameterCount (*net->fuse_layer), 12481);
}

TEST (M2SNet, NamesFollowReferenceKeys)
{
    M2SNet net;
    const auto params = net->named_parameters();
    const auto buffers = net->named_buffers();
    for (const char* key :
         { "music_encoder.conv4.1.weight", "motion_encoder.st_gcn.data_bn.weight",
           "motion_encoder.st_gcn.st_gcn_networks.9.gcn.conv.weight",
           "motion_encoder.st_gcn.st_gcn_networks.0.tcn.2.weight", "motion_encoder.st_gcn.st_gcn_networks.3.tcn.3.bias",
           "motion_encoder.st_gcn.edge_importance.9", "motion_encoder.st_gcn.fcn.weight", "motion_encoder.fc.0.weight",
           "fuse_layer.4.bias" })
        EXPECT_NE (params.find (key), nullptr) << key;
    EXPECT_NE (buffers.find ("motion_encoder.st_gcn.A"), nullptr);
    EXPECT_EQ (params.size() + buffers.size(), 234u); // the reference file's entry count
}

TEST (MotionEncoder, GraphIsNormalisedByColumnDegree)
{
    const auto A = conductorGraph()[0];
    const std::vector<int> degrees { 5, 3, 3, 2, 2, 5, 5, 3, 3, 2, 2, 3, 3 };
    for (int j = 0; j < 13; ++j)
    {
        EXPECT_NEAR (A[j][j].item<float>(), 1.0f / float (degrees[size_t (j)]), 1e-7f) << j;
        EXPECT_NEAR (A.select (1, j).sum().item<float>(), 1.0f, 1e-6f) << j;
    }
    EXPECT_TRUE (torch::allclose (A > 0, A.t() > 0));
}

TEST (MotionEncoder, ShapesForOddLengthsAndFeatureList)
{
    torch::manual_seed (4);
    MotionEncoder encoder;
    encoder->eval();
    torch::NoGradGuard noGrad;
    for (int64_t frames : { 1, 2, 29, 31, 301 })
        EXPECT_EQ (encoder->forward (torch::rand ({ 3, frames, 13, 2 })).sizes(),
                   (std::vector<int64_t> { 3, frames, 64 }));
    const auto maps = encoder->features (torch::rand ({ 2, 31, 13, 2 }));
    ASSERT_EQ (maps.size(), 12u);
    EXPECT_EQ (maps.front().sizes(), (std::vector<int64_t> { 2, 26, 31 }));
    EXPECT_EQ (maps[5].sizes(), (std::vector<int64_t> { 2, 416, 31 }));
    EXPECT_EQ (maps.back().sizes(), (std::vector<int64_t> { 2, 64, 31 }));
    EXPECT_THROW (encoder->forward (torch::rand ({ 2, 31, 12, 2 })), Error);
}

TEST (M2SNet, SyncIsAPerFrameProbabilityAndNeedsThreeMelFramesPerMotionFrame)
{
    torch::manual_seed (5);
    M2SNet net;
    net->eval();
    torch::NoGradGuard noGrad;
    const auto p = net->forward (torch::rand ({ 2, 93, 128 }), torch::rand ({ 2, 31, 13, 2 }));
    EXPECT_EQ (p.sizes(), (std::vector<int64_t> { 2, 31, 1 }));
    EXPECT_TRUE ((p >= 0).all().item<bool>() && (p <= 1).all().item<bool>());
    EXPECT_THROW (net->forward (torch::rand ({ 2, 92, 128 }), torch::rand ({ 2, 31, 13, 2 })), Error);
}

TEST (MotionEncoder, BatchNormTrainAndEvalDiffer)
{
    torch::manual_seed (6);
    MotionEncoder encoder;
    torch::NoGradGuard noGrad;
    const auto motion = torch::rand ({ 4, 20, 13, 2 }) * 0.1f + 0.5f;
    encoder->eval();
    const auto evalOut = encoder->forward (motion);
    encoder->train();
    const auto trainOut = encoder->forward (motion);
    EXPECT_LT (trainOut.mean (std::vector<int64_t> { 0, 1 }).abs().max().item<float>(), 1e-4f);
    EXPECT_GT ((trainOut - evalOut).abs().max().item<float>(), 1e-3f);
}
