#include "models/TorchArchive.h"

#include "ictus/Error.h"

#include "TestSupport.h"

#include <fstream>

using namespace ictus;

TEST (TorchArchive, ReadsTheAuthorsM2SNetStateDictOnTheCpu)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto archive = readTorchArchive (test::referencePath ("public-weights/M2SNet_test_official_pretrained.pt"));
    ASSERT_EQ (archive.tensors.size(), 234u);
    EXPECT_TRUE (archive.scalars.empty());
    EXPECT_EQ (archive.tensors.front().first, "music_encoder.conv1.0.conv2d_layer.0.weight");
    EXPECT_EQ (archive.tensors.back().first, "fuse_layer.4.bias");
    const auto& A = archive.tensor ("motion_encoder.st_gcn.A");
    EXPECT_EQ (A.sizes(), (std::vector<int64_t> { 1, 13, 13 }));
    EXPECT_TRUE (A.device().is_cpu());
    // Spec §3.2: A[i][j] = adj[i][j] / deg(j); node 0 has degree 5, node 3 degree 2, and 0-1 is an edge.
    EXPECT_NEAR (A[0][0][0].item<float>(), 0.2f, 1e-7f);
    EXPECT_NEAR (A[0][1][3].item<float>(), 0.5f, 1e-7f);
    const auto& batches = archive.tensor ("motion_encoder.st_gcn.data_bn.num_batches_tracked");
    EXPECT_EQ (batches.scalar_type(), torch::kLong);
    EXPECT_EQ (batches.item<int64_t>(), 90712); // spec §3.4: 4 x 58 x 391
}

TEST (TorchArchive, KeepsSharedStoragesOfTheGanAliases)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto archive = readTorchArchive (test::referencePath ("public-weights/M2SGAN_official_pretrained.pt"));
    ASSERT_EQ (archive.tensors.size(), 278u);
    const auto& a = archive.tensor ("tcn.TCN.tcn.tcn.network.0.conv1.weight_v");
    const auto& b = archive.tensor ("tcn.TCN.tcn.tcn.network.0.net.0.weight_v");
    EXPECT_EQ (a.data_ptr(), b.data_ptr());
    EXPECT_EQ (a.sizes(), (std::vector<int64_t> { 64, 128, 5 }));
}

TEST (TorchArchive, ReadsDiffusionConductorTrainerDictsWithScalars)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto archive = readTorchArchive (test::referencePath ("golden/dc_denoiser_2layer_T300.tar"));
    EXPECT_EQ (archive.integer ("ep"), 0);
    EXPECT_EQ (archive.integer ("total_it"), 0);
    EXPECT_EQ (archive.tensor ("encoder.sequence_embedding").sizes(), (std::vector<int64_t> { 300, 128 }));
    const auto music = archive.tensorsUnder ("encoder.music_encoder.");
    EXPECT_EQ (music.size(), 63u);
    EXPECT_EQ (music.front().first, "conv1.0.conv2d_layer.0.weight");
}

TEST (TorchArchive, MissingOrForeignFilesAreClearErrors)
{
    EXPECT_THROW (readTorchArchive ("/nonexistent/model.pt"), Error);
    const auto path = test::tempDir ("torcharchive") + "/not-a-zip.pt";
    std::ofstream (path) << "this is not a zip file";
    try
    {
        readTorchArchive (path);
        FAIL() << "no error";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("not a PyTorch zip checkpoint"), std::string::npos) << e.what();
    }
}

TEST (TorchArchive, TheArchivesTheFuzzerCrashedOnAreRefusedWithAClearError)
{
    // tests/fuzz/corpus/*/regression-*: a tensor view whose sizes and strides differ in length (read past the end of
    // the strides) and one beyond an empty storage. Under scripts/test.sh --sanitize the old reads fail this test.
    for (const auto* name :
         { "torch_archive/regression-empty-shape-stride.pt", "checkpoint/regression-empty-shape-stride.tar" })
    {
        const auto path = std::string (ICTUS_SOURCE_DIR) + "/tests/fuzz/corpus/" + name;
        ASSERT_TRUE (std::ifstream (path).good()) << path;
        try
        {
            readTorchArchive (path);
            ADD_FAILURE() << "no error for " << name;
        }
        catch (const Error& e)
        {
            EXPECT_NE (std::string (e.what()).find (path), std::string::npos) << e.what();
        }
    }
}
