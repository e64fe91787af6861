// A beat-phase model (train-diffusion --beat-phase): its condition is the music encoder's features and the beat
// phase tracked over the whole piece, in training (musicFeatures) and in generation (Conductor, long-form) alike.
#include "api/ConductorImpl.h"
#include "ictus/Error.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "beats/BeatDecoder.h"
#include "beats/BeatPhase.h"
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

/** `seconds` (20 by default) of a 120 BPM click-like mel: a loud frame every 45 mel frames (0.5 s) over a quiet
 * background. */
MelFrames clickMel (int seconds = 20)
{
    MelFrames m;
    m.frames = seconds * 90;
    for (int f = 0; f < m.frames; ++f)
        for (int b = 0; b < 128; ++b)
            m.values.push_back (f % 45 == 10 ? 0.9f : 0.2f);
    return m;
}

/** A bar-phase model (64 + 3 + 6 features) that finds its beats with a small beat network. */
DiffusionModel barPhaseModel()
{
    DiffusionModelConfig c;
    c.beatPhase = c.barPhase = true;
    c.beatNet = BeatNetConfig { 8, 3, 5, 0.0 };
    c.denoiser.musicFeats = c.conditionWidth();
    c.guidanceTrained = true;
    auto m = test::tinyDiffusionModel (c, 6);
    m->eval();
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
    Request o;
    o.guidance = 1.0f; // conditional sampling, as the direct paths below
    o.steps = 3;
    o.holdFraming = false; // as LongFormOptions' default, which the direct path below uses
    const auto motion = makeConductor (model, "test:beat-phase", "0")->generate (mel, o).raw;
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
    EXPECT_FALSE (torch::allclose (withPhase, direct (torch::zeros ({ 600, 3 }))))
        << "and the phase changes the motion";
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

TEST (BeatPhaseModel, GeneratingUpToAFrameUsesTheMusicBeyondItAsLookAhead)
{
    auto model = beatPhaseModel();
    const auto mel = clickMel();
    Request o;
    o.guidance = 1.0f; // conditional sampling, as the direct paths below
    o.steps = 3;
    o.holdFraming = false; // as LongFormOptions' default, which the direct path below uses
    o.untilFrame = 450;    // 15 s of the 20
    auto conductor = makeConductor (model, "test:beat-phase", "0");
    const auto ahead = conductor->extend (Motion(), mel, o);
    ASSERT_EQ (ahead.frames, 450);
    LongFormOptions lf;
    lf.sample.steps = 3;
    lf.window = 60;
    lf.frames = 450;
    const auto direct =
        model->denormalizeMotion (generateLongForm (model->denoiser, model->diffusion, model->featurizer(),
                                                    tensorOf (mel), {}, lf, {}, model->pieceFeatures (mel)));
    EXPECT_EQ (ahead.xy, std::vector<float> (direct.data_ptr<float>(), direct.data_ptr<float>() + direct.numel()))
        << "the beats and music features of the whole mel, the motion only up to the frame";
    MelFrames cut = mel;
    cut.frames = 1350;
    cut.values.resize (std::size_t (cut.frames) * 128);
    o.untilFrame = 0;
    EXPECT_NE (conductor->generate (cut, o).raw.xy, ahead.xy) << "the mel after frame 450 changes the frames before it";
    const auto all = conductor->extend (ahead, mel, o);
    ASSERT_EQ (all.frames, 600);
    EXPECT_TRUE (std::equal (ahead.xy.begin(), ahead.xy.end(), all.xy.begin())) << "and a later extension keeps them";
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

TEST (BeatPhaseModel, ABeatNetworkFindsTheBeatsAndBarsOfTheConditionAndTravelsInTheCheckpoint)
{
    auto model = barPhaseModel();
    const auto mel = clickMel();
    const auto rows = model->pieceFeatures (mel);
    ASSERT_EQ (rows.sizes(), (std::vector<int64_t> { 600, 9 }));
    const auto a = model->beat_net->activations (mel.values.data(), mel.frames);
    const auto expected = model->beatRows (decodeBars (decodeBeats (a.beat), a.downbeat), 600);
    EXPECT_TRUE (torch::equal (rows, expected)) << "the network's activations, decoded";
    EXPECT_EQ (model->musicFeatures (tensorOf (mel).unsqueeze (0)).size (2), 73);
    const auto path = test::tempDir ("bar-phase-ckpt") + "/bar.ictus";
    auto checkpoint = makeDiffusionCheckpoint (model, {});
    saveCheckpoint (path, checkpoint);
    auto loaded = diffusionModelFrom (loadCheckpoint (path, diffusionKind));
    ASSERT_TRUE (loaded->config.beatNet.has_value());
    EXPECT_EQ (loaded->config.beatNet->channels, 8);
    EXPECT_TRUE (torch::equal (loaded->pieceFeatures (mel), rows)) << "the beat network's weights are in the file";
}

TEST (BeatPhaseModel, GivenBeatsAreFollowedAndTheirBarsFoundWhenNotGiven)
{
    auto model = barPhaseModel();
    const auto mel = clickMel();
    BeatGrid given { { 1.0, 1.6, 2.2, 2.8, 3.4, 4.0 }, { 0, 1, 2, 0, 1, 2 }, { 3, 3, 3, 3, 3, 3 } };
    EXPECT_TRUE (torch::equal (model->pieceFeatures (mel, 0, given), model->beatRows (given, 600)));
    BeatGrid beatsOnly { given.seconds, {}, {} };
    const auto a = model->beat_net->activations (mel.values.data(), mel.frames);
    EXPECT_TRUE (torch::equal (model->pieceFeatures (mel, 0, beatsOnly),
                               model->beatRows (decodeBars (given.seconds, a.downbeat), 600)));
    Request o;
    o.guidance = 1.0f; // conditional sampling, as the direct paths below
    o.steps = 2;
    auto conductor = makeConductor (model, "test:bar-phase", "0");
    const auto found = conductor->generate (mel, o).raw;
    o.beats = given;
    EXPECT_NE (conductor->generate (mel, o).raw.xy, found.xy) << "the given beats change the motion";
    o.beats.seconds = { 2.0, 1.0 };
    EXPECT_THROW (conductor->generate (mel, o).raw, Error) << "beats out of order";
}

TEST (BeatPhaseModel, AnExtensionFollowsGivenBeatsAsTheWholePieceDoes)
{
    auto model = barPhaseModel();
    const auto mel = clickMel (90);
    BeatGrid given;
    for (int b = 0; b * 0.6 < 90.0; ++b)
    {
        given.seconds.push_back (0.3 + b * 0.6);
        given.indexInBar.push_back (b % 4);
        given.beatsPerBar.push_back (4);
    }
    const auto whole = model->pieceFeatures (mel, 0, given), extension = model->pieceFeatures (mel, 2000, given);
    const int first = 2000 - DiffusionModelImpl::trackingContext;
    EXPECT_TRUE (
        torch::allclose (extension.narrow (0, first, 2700 - first), whole.narrow (0, first, 2700 - first), 0.0, 1e-5))
        << "the given beats, moved to the tracked music's start, give the same rows";
    EXPECT_EQ (extension.narrow (0, 0, first).abs().max().item<float>(), 0.0f);
}

TEST (BeatPhaseModel, BarPhaseWithoutBeatPhaseOrWithTheWrongWidthIsRefused)
{
    auto json = barPhaseModel()->config.toJson();
    EXPECT_NO_THROW (DiffusionModelConfig::fromJson (json));
    json["denoiser"]["music_feats"] = 67;
    EXPECT_THROW (DiffusionModelConfig::fromJson (json), Error);
    json["beat_phase"] = false;
    json["bar_phase"] = true;
    EXPECT_THROW (DiffusionModelConfig::fromJson (json), Error);
}

TEST (BeatPhaseModel, AGenerationReportsTheBeatsItFollowedFromItsOwnPass)
{
    auto model = barPhaseModel();
    const auto mel = clickMel();
    auto conductor = makeConductor (model, "test:bar-phase", "0");
    Request o;
    o.guidance = 1.0f; // conditional sampling, as the direct paths below
    o.steps = 2;
    BeatGrid followed;
    const auto motion = conductor->extend (Motion(), mel, o, {}, nullptr, &followed);
    const auto found = conductor->followedBeats (mel, o);
    ASSERT_GE (found.seconds.size(), 2u);
    EXPECT_EQ (followed.seconds, found.seconds) << "the beats followedBeats finds, without finding them again";
    EXPECT_EQ (followed.indexInBar, found.indexInBar);
    EXPECT_EQ (followed.beatsPerBar, found.beatsPerBar);
    EXPECT_EQ (motion.xy, conductor->generate (mel, o).raw.xy) << "asking for them changes nothing";
    o.beats = BeatGrid { { 1.0, 1.6, 2.2, 2.8 }, { 0, 1, 2, 0 }, { 3, 3, 3, 3 } };
    conductor->extend (Motion(), mel, o, {}, nullptr, &followed);
    EXPECT_EQ (followed.seconds, o.beats.seconds) << "given beats are the ones followed";
    EXPECT_EQ (followed.indexInBar, o.beats.indexInBar);
}

TEST (BeatPhaseModel, AnExtensionReportsTheBeatsOfTheMusicItTrackedFromThePiecesStart)
{
    auto model = barPhaseModel();
    const auto mel = clickMel (90);
    BeatGrid tracked;
    model->pieceFeatures (mel, 2000, {}, &tracked);
    const int first = 2000 - DiffusionModelImpl::trackingContext;
    MelFrames tail = mel;
    tail.frames -= 3 * first;
    tail.values.erase (tail.values.begin(), tail.values.begin() + std::ptrdiff_t (3) * first * 128);
    const auto inTail = model->findBeats (tail.values.data(), tail.frames);
    ASSERT_GE (inTail.seconds.size(), 2u);
    ASSERT_EQ (tracked.seconds.size(), inTail.seconds.size());
    for (std::size_t i = 0; i < inTail.seconds.size(); ++i)
        EXPECT_NEAR (tracked.seconds[i], inTail.seconds[i] + first / 30.0, 1e-9)
            << "beat " << i << ", moved to the piece's time";
    EXPECT_EQ (tracked.indexInBar, inTail.indexInBar);
}
