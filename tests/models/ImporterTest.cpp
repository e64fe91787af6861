#include "models/Importer.h"

#include "ictus/Error.h"

#include "TestSupport.h"

using namespace ictus;

TEST (Importer, FoldsWeightNormStripsModulePrefixAndSkipsAliases)
{
    const auto g = torch::tensor ({ 2.0f, 3.0f }).view ({ 2, 1, 1 });
    const auto v = torch::tensor ({ 3.0f, 4.0f, 0.0f, 0.0f, 0.0f, 5.0f }).view ({ 2, 1, 3 });
    const NamedTensors raw { { "module.a.network.0.conv1.weight_g", g },
                             { "module.a.network.0.conv1.weight_v", v },
                             { "module.a.network.0.conv1.bias", torch::zeros ({ 2 }) },
                             { "module.a.network.0.net.0.weight_g", g },
                             { "module.a.network.0.net.0.weight_v", v } };
    const auto out = normaliseReferenceKeys (raw);
    ASSERT_EQ (out.size(), 2u);
    EXPECT_EQ (out[0].first, "a.network.0.conv1.weight");
    EXPECT_EQ (out[1].first, "a.network.0.conv1.bias");
    // Row 0: v = (3, 4, 0), |v| = 5, g = 2 -> (1.2, 1.6, 0); row 1: v = (0, 0, 5), g = 3 -> (0, 0, 3).
    const auto expected = torch::tensor ({ 1.2f, 1.6f, 0.0f, 0.0f, 0.0f, 3.0f }).view ({ 2, 1, 3 });
    EXPECT_TRUE (torch::allclose (out[0].second, expected, 1e-6, 1e-7));
}

TEST (Importer, StrictLoadingListsMissingAndUnknownKeys)
{
    MusicEncoder encoder;
    auto tensors = stateDict (*encoder);
    tensors.erase (tensors.begin());
    tensors.emplace_back ("conv9.weight", torch::zeros ({ 1 }));
    try
    {
        loadStateDict (*encoder, tensors, "file.pt");
        FAIL() << "no error";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("missing keys: conv1.0.conv2d_layer.0.weight"), std::string::npos)
            << e.what();
    }
    tensors = stateDict (*encoder);
    tensors.emplace_back ("conv9.weight", torch::zeros ({ 1 }));
    try
    {
        loadStateDict (*encoder, tensors, "file.pt");
        FAIL() << "no error";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("unexpected keys: conv9.weight"), std::string::npos) << e.what();
    }
}

TEST (Importer, AcceptsDataParallelPrefixedM2SNetKeys)
{
    M2SNet source;
    NamedTensors prefixed;
    for (const auto& [key, t] : stateDict (*source))
        prefixed.emplace_back ("module." + key, t);
    M2SNet target (false);
    loadStateDict (*target, normaliseReferenceKeys (prefixed), "dc.pt");
    EXPECT_TRUE (torch::equal (target->fuse_layer->named_parameters()["4.weight"],
                               source->fuse_layer->named_parameters()["4.weight"]));
}

TEST (Importer, DetectsWhichAuthorsModelAFileHolds)
{
    ICTUS_REQUIRE_REFERENCE();
    EXPECT_EQ (detectReferenceKind (
                   readTorchArchive (test::referencePath ("public-weights/M2SNet_test_official_pretrained.pt"))),
               ReferenceKind::m2snet);
    EXPECT_EQ (
        detectReferenceKind (readTorchArchive (test::referencePath ("public-weights/M2SGAN_official_pretrained.pt"))),
        ReferenceKind::m2sgan);
    EXPECT_EQ (detectReferenceKind (readTorchArchive (test::referencePath ("golden/dc_denoiser_2layer_T300.tar"))),
               ReferenceKind::diffusionConductor);
}
