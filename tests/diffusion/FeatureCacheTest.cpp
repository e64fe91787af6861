// The music-feature cache of the diffusion trainer: each window's cached features are the whole clip's eval-mode
// encoder output at the window's frames, and windows leaving a clip are refused.
#include "diffusion/DiffusionTraining.h"
#include "diffusion/FeatureCache.h"

#include "TestSupport.h"
#include "ictus/Error.h"
#include "core/NpyTensor.h"
#include "beats/BeatPhase.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <tuple>

namespace fs = std::filesystem;
using namespace ictus;

namespace
{
/** A split of two random clips, of 4 s and 6 s, in ConductorMotion100 layout. */
std::string writeSplit()
{
    const auto root = test::tempDir ("feature-cache");
    torch::manual_seed (7);
    for (int k = 0; k < 2; ++k)
    {
        const auto folder = fs::path (root) / "train" / std::to_string (k);
        fs::create_directories (folder);
        const int frames = 120 + 60 * k;
        writeNpyTensor ((folder / "mel.npy").string(), torch::rand ({ 3 * frames, 128 }) * 2 - 1);
        writeNpyTensor ((folder / "motion.npy").string(), torch::rand ({ frames, 13, 2 }));
    }
    return root;
}
} // namespace

TEST (MusicFeatureCache, WindowsAreTheWholeClipFeaturesAtTheirFrames)
{
    const ConductorDataset data (writeSplit(), "train");
    DiffusionModel model;
    model->eval();
    MusicFeatureCache cache (model, data);
    EXPECT_EQ (cache.bytes(), std::size_t ((120 + 180) * 64 * 4));
    const auto batch = cache.batch ({ { 0, 10 }, { 1, 100 } }, 40);
    ASSERT_EQ (batch.sizes(), (torch::IntArrayRef { 2, 40, 64 }));
    for (int row = 0; row < 2; ++row)
    {
        const auto mel = readNpyTensor (data.clip (row).melPath).unsqueeze (0);
        const auto whole = model->musicFeatures (mel)[0];
        const int start = row == 0 ? 10 : 100;
        EXPECT_TRUE (torch::equal (batch[row], whole.narrow (0, start, 40))) << "row " << row;
    }
}

TEST (MotionStatistics, AreTheMeanPoseAndTheRmsDeviationOverEveryFrame)
{
    const ConductorDataset data (writeSplit(), "train");
    const auto all = torch::cat ({ readNpyTensor (data.clip (0).motionPath), readNpyTensor (data.clip (1).motionPath) })
                         .reshape ({ -1, 26 })
                         .to (torch::kFloat64);
    const auto [mean, scale] = motionStatistics (data);
    ASSERT_EQ (mean.size(), 26u);
    const auto expectedMean = all.mean (0);
    for (int j = 0; j < 26; ++j)
        EXPECT_NEAR (mean[std::size_t (j)], expectedMean[j].item<double>(), 1e-6);
    EXPECT_NEAR (scale, (all - expectedMean).pow (2).mean().sqrt().item<double>(), 1e-6);
}

TEST (MotionStatistics, NormalizationRoundTripsAndIsStoredInTheConfig)
{
    const ConductorDataset data (writeSplit(), "train");
    DiffusionModelConfig config;
    std::tie (config.motionMean, config.motionScale) = motionStatistics (data);
    DiffusionModel model (config);
    const auto x = readNpyTensor (data.clip (0).motionPath).reshape ({ 1, -1, 26 });
    const auto n = model->normalizeMotion (x);
    EXPECT_NEAR (n.pow (2).mean().item<double>(), 1.0, 0.2) << "about unit scale";
    EXPECT_TRUE (torch::allclose (model->denormalizeMotion (n), x, 1e-5, 1e-6));
    const auto back = DiffusionModelConfig::fromJson (config.toJson());
    EXPECT_EQ (back.motionMean, config.motionMean);
    EXPECT_DOUBLE_EQ (back.motionScale, config.motionScale);
    auto bad = config.toJson();
    bad["motion_mean"] = std::vector<float> (3, 0.0f);
    EXPECT_THROW (DiffusionModelConfig::fromJson (bad), Error);
    EXPECT_TRUE (torch::equal (DiffusionModel (DiffusionModelConfig())->normalizeMotion (x), x))
        << "no statistics: raw";
}

TEST (MusicFeatureCache, RefusesAWindowThatLeavesItsClip)
{
    const ConductorDataset data (writeSplit(), "train");
    DiffusionModel model;
    MusicFeatureCache cache (model, data);
    EXPECT_THROW (cache.batch ({ { 0, 100 } }, 40), Error);
    EXPECT_THROW (cache.batch ({ { 2, 0 } }, 40), Error);
    EXPECT_NO_THROW (cache.batch ({ { 0, 80 } }, 40));
}

TEST (MusicFeatureCache, UsesEvalModeBatchNormEvenWhileTheModelTrains)
{
    const ConductorDataset data (writeSplit(), "train");
    DiffusionModel model;
    model->train();
    MusicFeatureCache cache (model, data);
    const auto mel = readNpyTensor (data.clip (0).melPath).unsqueeze (0);
    EXPECT_TRUE (torch::equal (cache.batch ({ { 0, 0 } }, 120)[0], model->musicFeatures (mel, false)[0]));
    EXPECT_TRUE (model->is_training());
}

TEST (MusicFeatureCache, ABeatPhaseModelTakesThePhaseOfTheTrueBeatsWhereAClipHasThemWhenAsked)
{
    const auto root = writeSplit();
    std::ofstream (root + "/train/0/truth.json") << R"({"beats": [0.5, 1.0, 1.5, 2.0, 2.5]})"; // clip 1 has none
    const ConductorDataset data (root, "train");
    DiffusionModelConfig c;
    c.beatPhase = true;
    c.denoiser.musicFeats = musicFeatureWidth + beatPhaseWidth;
    DiffusionModel model (c);
    model->eval();
    MusicFeatureCache tracked (model, data), truth (model, data, BeatSource::truthWhereKnown);
    const auto phaseOf = [] (const MusicFeatureCache& cache, int clip, int frames) {
        return cache.batch ({ { clip, 0 } }, frames)[0].narrow (1, musicFeatureWidth, beatPhaseWidth);
    };
    const auto expected = beatPhaseFeatures ({ 0.5, 1.0, 1.5, 2.0, 2.5 }, 120, layout::motionFps);
    EXPECT_TRUE (
        torch::equal (phaseOf (truth, 0, 120), torch::from_blob (const_cast<float*> (expected.data()), { 120, 3 })));
    EXPECT_FALSE (torch::equal (phaseOf (truth, 0, 120), phaseOf (tracked, 0, 120)));
    EXPECT_TRUE (torch::equal (phaseOf (truth, 1, 180), phaseOf (tracked, 1, 180)))
        << "no truth.json: the tracked beats";
    EXPECT_TRUE (torch::equal (truth.batch ({ { 0, 0 } }, 120).narrow (2, 0, 64),
                               tracked.batch ({ { 0, 0 } }, 120).narrow (2, 0, 64)));
}

TEST (TruthBeats, AreReadFromASyntheticClipsTruthJsonAndEmptyWithoutOne)
{
    const auto root = test::tempDir ("truth-beats");
    std::ofstream (root + "/truth.json") << R"({"beats": [0.25, 0.75], "meter": []})";
    EXPECT_EQ (readTruthBeats (root), (std::vector<double> { 0.25, 0.75 }));
    EXPECT_TRUE (readTruthBeats (root + "/missing").empty());
    std::ofstream (root + "/truth.json") << "not json";
    EXPECT_TRUE (readTruthBeats (root).empty());
}

TEST (DiffusionConfig, AWrongTypeAFractionOrANumberTooLargeIsAClearError)
{
    // Found by tests/fuzz (ModelConfigFuzzer): a float too large for an int was undefined behaviour in the JSON
    // library's conversion, and a string where a number belongs escaped as the library's own exception.
    auto json = DiffusionModelConfig().toJson();
    for (const nlohmann::json& bad :
         { nlohmann::json (1.8e25), nlohmann::json ("eight"), nlohmann::json (2.5), nlohmann::json::array() })
    {
        json["denoiser"]["num_layers"] = bad;
        EXPECT_THROW (DiffusionModelConfig::fromJson (json), Error) << bad.dump();
    }
    json["denoiser"]["num_layers"] = 8.0; // a whole number written as a float is still one
    EXPECT_EQ (DiffusionModelConfig::fromJson (json).denoiser.layers, 8);
    json["denoiser"]["latent_dim"] = 65536; // a corrupt size is refused before such a model is allocated
    try
    {
        DiffusionModelConfig::fromJson (json);
        ADD_FAILURE() << "a 1.4 T parameter denoiser was accepted";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("M parameters"), std::string::npos) << e.what();
    }
    EXPECT_THROW (DiffusionModelConfig::fromJson (nlohmann::json::array()), Error);
}
