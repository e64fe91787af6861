// A beat-phase model (train-diffusion --beat-phase): its condition is the music encoder's features and the beat
// phase tracked over the whole piece, in training (musicFeatures) and in generation (Conductor, long-form) alike.
#include "api/ConductorImpl.h"
#include "core/Error.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "metrics/BeatPhase.h"
#include "TestSupport.h"
#include "TinyModel.h"

#include <gtest/gtest.h>

using namespace ictus;

namespace
{
DiffusionModel beatPhaseModel()
{
    DiffusionModelConfig c;
    c.beatPhase = true;
    c.denoiser.musicFeats = musicFeatureWidth + beatPhaseWidth;
    c.guidanceTrained = true;
    auto m = test::tinyDiffusionModel (c, 5);
    m->eval();
    return m;
}

/** `seconds` (20 by default) of a 120 BPM click-like mel: a loud frame every 45 mel frames (0.5 s) over a quiet background. */
MelFrames clickMel (int seconds = 20)
{
    MelFrames m;
    m.frames = seconds * 90;
    for (int f = 0; f < m.frames; ++f)
        for (int b = 0; b < 128; ++b)
            m.values.push_back (f % 45 == 10 ? 0.9f : 0.2f);
    return m;
}

torch::Tensor tensorOf (const MelFrames& mel)
{
    return torch::from_blob (const_cast<float*> (mel.values.data()), { mel.frames, 128 }, torch::kFloat32).clone();
}
} // namespace

TEST (BeatPhaseModel, ConditionIsTheMusicEncoderFeaturesThenTheTrackedBeatPhase)
{
    auto model = beatPhaseModel();
    const auto mel = clickMel();
    const auto condition = model->musicFeatures (tensorOf (mel).unsqueeze (0));
    ASSERT_EQ (condition.sizes(), (std::vector<int64_t> { 1, 600, 67 }));
    EXPECT_TRUE (torch::equal (condition.narrow (2, 0, 64), model->featurizer() (tensorOf (mel).unsqueeze (0))));
    const auto phase = beatPhaseFeatures (mel);
    const auto expected = torch::from_blob (const_cast<float*> (phase.data()), { 1, 600, 3 }, torch::kFloat32);
    EXPECT_TRUE (torch::equal (condition.narrow (2, 64, 3), expected));
    EXPECT_TRUE (torch::equal (model->pieceFeatures (mel), expected[0]));
    EXPECT_GT (expected.narrow (2, 1, 1).abs().sum().item<double>(), 100.0) << "the clicks give a beat phase";
}

TEST (BeatPhaseModel, GenerationConditionsEveryWindowOnThePiecesBeatPhase)
{
    auto model = beatPhaseModel();
    const auto mel = clickMel();
    GenerateOptions o;
    o.steps = 3;
    const auto motion = makeConductor (model, "test:beat-phase", "0")->generate (mel, o);
    ASSERT_EQ (motion.frames, 600);
    LongFormOptions lf;
    lf.sample.steps = 3;
    lf.window = 60;
    auto direct = [&] (const torch::Tensor& piece)
    {
        return model->denormalizeMotion (generateLongForm (model->denoiser, model->diffusion, model->featurizer(),
                                                           tensorOf (mel), {}, lf, {}, piece));
    };
    const auto withPhase = direct (model->pieceFeatures (mel));
    const std::vector<float> generated (withPhase.data_ptr<float>(), withPhase.data_ptr<float>() + withPhase.numel());
    EXPECT_EQ (motion.xy, generated) << "the conductor passes the tracked beat phase of the whole piece";
    EXPECT_FALSE (torch::allclose (withPhase, direct (torch::zeros ({ 600, 3 })))) << "and the phase changes the motion";
    EXPECT_THROW (direct (torch::zeros ({ 599, 3 })), Error) << "one row of piece features per motion frame";
    EXPECT_THROW (direct ({}), Error) << "a beat-phase model without its phase is refused, not run on 64 features";
}

TEST (BeatPhaseModel, AnExtensionTracksOnlyTheLastThirtySecondsBeforeWhatItGenerates)
{
    auto model = beatPhaseModel();
    const auto mel = clickMel (90);
    const auto whole = model->pieceFeatures (mel), extension = model->pieceFeatures (mel, 2000);
    ASSERT_EQ (extension.sizes(), whole.sizes());
    const int first = 2000 - DiffusionModelImpl::trackingContext;
    EXPECT_EQ (extension.narrow (0, 0, first).abs().max().item<float>(), 0.0f) << "the music before is not tracked";
    MelFrames tail = mel;
    tail.frames -= 3 * first;
    tail.values.erase (tail.values.begin(), tail.values.begin() + 3 * first * 128);
    EXPECT_TRUE (torch::equal (extension.narrow (0, first, 2700 - first), model->pieceFeatures (tail)));
    EXPECT_TRUE (torch::equal (model->pieceFeatures (mel, DiffusionModelImpl::trackingContext), whole))
        << "an extension within 30 s of the start tracks everything";
}

TEST (BeatPhaseModel, CheckpointKeepsTheSwitchAndAMismatchedConfigIsRefused)
{
    auto model = beatPhaseModel();
    const auto path = test::tempDir ("beat-phase-ckpt") + "/bp.ictus";
    auto checkpoint = makeDiffusionCheckpoint (model, {});
    saveCheckpoint (path, checkpoint);
    auto loaded = diffusionModelFrom (loadCheckpoint (path, diffusionKind));
    EXPECT_TRUE (loaded->config.beatPhase);
    EXPECT_EQ (loaded->config.denoiser.musicFeats, 67);
    auto json = model->config.toJson();
    json["denoiser"]["music_feats"] = 64;
    EXPECT_THROW (DiffusionModelConfig::fromJson (json), Error);
    json["beat_phase"] = false;
    EXPECT_NO_THROW (DiffusionModelConfig::fromJson (json));
}
