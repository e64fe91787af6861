// Exactness against the reference code's outputs (../shared/reference/golden, PyTorch 1.13 CPU, eval mode).
// The authors' weights are used here only to test that Ictus computes what their code computes.
#include "models/Importer.h"

#include "core/NpyTensor.h"

#include "TestSupport.h"

#include <fstream>
#include <regex>
#include <sstream>
#include <cstring>

using namespace ictus;

namespace
{
/** A golden float32 .npy, C or Fortran order (core/Npy reads C order only; some golden outputs are Fortran order). */
torch::Tensor golden (const std::string& name)
{
    const auto path = test::referencePath ("golden/" + name);
    std::ifstream in (path, std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    const auto file = bytes.str();
    const size_t headerLength = size_t (uint8_t (file[8])) | size_t (uint8_t (file[9])) << 8;
    const auto header = file.substr (10, headerLength);
    if (header.find ("'fortran_order': True") == std::string::npos)
        return readNpyTensor (path);
    EXPECT_NE (header.find ("'<f4'"), std::string::npos) << path;
    std::smatch m;
    const auto shapeFound = std::regex_search (header, m, std::regex (R"(\(([0-9, ]*)\))"));
    EXPECT_TRUE (shapeFound) << path;
    std::vector<int64_t> reversed;
    std::stringstream dims (m[1].str());
    for (std::string d; std::getline (dims, d, ',');)
        if (d.find_first_of ("0123456789") != std::string::npos)
            reversed.insert (reversed.begin(), std::stoll (d));
    auto t = torch::empty (reversed);
    std::memcpy (t.data_ptr(), file.data() + 10 + headerLength, size_t (t.nbytes()));
    std::vector<int64_t> order;
    for (int64_t d = t.dim() - 1; d >= 0; --d)
        order.push_back (d);
    return t.permute (order).contiguous();
}

/** Max |a - b| / (1e-3 + max |b|): a relative error normalised by the output's scale, printed for the report. */
double relativeError (const torch::Tensor& actual, const torch::Tensor& expected, const std::string& what)
{
    const double maxAbs = (actual - expected).abs().max().item<double>();
    const double scale = expected.abs().max().item<double>();
    std::printf ("%s: max abs error %.3g, output scale %.3g\n", what.c_str(), maxAbs, scale);
    return maxAbs / (1e-3 + scale);
}

std::string m2snetPath()
{
    return test::referencePath ("public-weights/M2SNet_test_official_pretrained.pt");
}
std::string m2sganPath()
{
    return test::referencePath ("public-weights/M2SGAN_official_pretrained.pt");
}
} // namespace

TEST (Golden, M2SNetMusicFeaturesMatchReference)
{
    ICTUS_REQUIRE_REFERENCE();
    auto net = importM2SNet (m2snetPath());
    torch::NoGradGuard noGrad;
    const auto out = net->music_encoder->forward (golden ("mel.npy").unsqueeze (0))[0];
    const auto expected = golden ("m2snet_music_features.npy");
    ASSERT_EQ (out.sizes(), expected.sizes());
    EXPECT_LT (relativeError (out, expected, "music features"), 1e-4);
}

TEST (Golden, M2SNetMotionFeaturesMatchReference)
{
    ICTUS_REQUIRE_REFERENCE();
    auto net = importM2SNet (m2snetPath());
    torch::NoGradGuard noGrad;
    const auto out = net->motion_encoder->forward (golden ("motion.npy").unsqueeze (0))[0];
    const auto expected = golden ("m2snet_motion_features.npy");
    ASSERT_EQ (out.sizes(), expected.sizes());
    EXPECT_LT (relativeError (out, expected, "motion features"), 1e-4);
    const auto maps = net->motion_encoder->features (golden ("motion.npy").unsqueeze (0));
    ASSERT_EQ (maps.size(), 12u);
    EXPECT_TRUE (torch::allclose (maps.back()[0], out.t()));
}

TEST (Golden, M2SNetSyncMatchesReference)
{
    ICTUS_REQUIRE_REFERENCE();
    auto net = importM2SNet (m2snetPath());
    c10::InferenceMode inference;
    const auto out = net->forward (golden ("mel.npy").unsqueeze (0), golden ("motion.npy").unsqueeze (0))[0];
    const auto expected = golden ("m2snet_sync.npy");
    ASSERT_EQ (out.sizes(), expected.sizes());
    EXPECT_LT (relativeError (out, expected, "sync"), 1e-4);
}

TEST (Golden, M2SGanMotionMatchesReference)
{
    ICTUS_REQUIRE_REFERENCE();
    auto generator = importM2SGan (m2sganPath());
    torch::NoGradGuard noGrad;
    const auto out = generator->forward (golden ("mel.npy").unsqueeze (0), golden ("noise.npy").unsqueeze (0))[0];
    const auto expected = golden ("m2sgan_motion.npy");
    ASSERT_EQ (out.sizes(), expected.sizes());
    EXPECT_LT (relativeError (out, expected, "m2sgan motion"), 1e-4);
}

TEST (Golden, ImportedParameterCountsEqualReference)
{
    ICTUS_REQUIRE_REFERENCE();
    auto net = importM2SNet (m2snetPath());
    EXPECT_EQ (parameterCount (*net), 162287);
    auto generator = importM2SGan (m2sganPath());
    EXPECT_EQ (parameterCount (*generator),
               381146 - 12 * 64); // spec 9.4 counts weight_g + weight_v; folding drops the 12 weight_g (64)
}
