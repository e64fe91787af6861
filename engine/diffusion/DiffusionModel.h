#pragma once

// The whole diffusion-stage model: the (frozen) contrastive music encoder, the denoiser, the Gaussian diffusion
// and what the model was trained with. Import of the authors' Diffusion-Conductor checkpoints. Inference only: the
// training step is in diffusion/DiffusionTraining.h (library ictus_diffusion_training).

#include "diffusion/Denoiser.h"
#include "diffusion/GaussianDiffusion.h"
#include "diffusion/LongForm.h"
#include "beats/BeatPhase.h"
#include "models/BeatNet.h"
#include "models/MusicEncoder.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ictus
{

/** The music encoder's feature width (spec §3.1). */
constexpr int musicFeatureWidth = 64;

/** What a distilled model (ictus distill) was trained to do: take exactly these steps, with its teacher's guidance
    folded in. */
struct DistilledSampling
{
    std::vector<int64_t> timesteps; ///< the student's schedule, descending in [0, diffusionSteps)
    float guidance = 1.0f;          ///< the teacher's guidance scale it reproduces without guidance
    std::string teacher;            ///< the teacher checkpoint's file name
    std::string teacherSha256;      ///< and its hex SHA-256
    double guidanceLow = 0.0;       ///< the teacher was guided at steps whose t / T lies in [guidanceLow,
    double guidanceHigh = 1.0;      ///< guidanceHigh] only (distill --guidance-interval; [0, 1]: every step)
    std::vector<int> alwaysGuided;  ///< and at these keypoints at every step (distill --always-guided)

    nlohmann::json toJson() const;
    static DistilledSampling fromJson (const nlohmann::json& json, int diffusionSteps);
};

/** Everything that defines a diffusion model besides its weights. */
struct DiffusionModelConfig
{
    DenoiserConfig denoiser;
    int diffusionSteps = 1000;
    Prediction prediction = Prediction::x0;
    int trainedFrames = 900;      ///< the window length it was trained on (B2 fixed: never generate longer windows)
    bool guidanceTrained = false; ///< trained with whole-sample condition dropout, so guidance != 1 is meaningful
    bool beatPhase = false;       ///< the condition also holds the beat phase (beatPhaseFeatures): 64 + 3 features
    bool barPhase = false;        ///< and the bar phase and meter (barPhaseFeatures): 6 more
    std::optional<BeatNetConfig> beatNet; ///< finds the beats (and bars) of the condition; without it librosa's tracker
    std::optional<DistilledSampling> distilled; ///< a few-step student's own schedule (none: any respaced schedule)

    /** Motion normalization: the diffusion runs on (x - motionMean) / motionScale. Empty mean = none (the
        reference's raw coordinates, whose deviations from the mean pose are ~0.05, far below the unit noise). */
    std::vector<float> motionMean;
    double motionScale = 1.0;

    nlohmann::json toJson() const;
    static DiffusionModelConfig fromJson (const nlohmann::json& json);

    /** The width of the condition: the music encoder's 64 features plus the beat and bar rows the model uses. */
    int conditionWidth() const
    {
        return musicFeatureWidth + (beatPhase ? beatPhaseWidth : 0) + (barPhase ? barPhaseWidth : 0);
    }

    /** The longest window that may be generated: min(trainedFrames, position table). */
    int maxWindow() const { return std::min (trainedFrames, denoiser.numFrames); }
};

/** Music encoder + denoiser; parameter names `music_encoder.*` and `denoiser.*`. */
struct DiffusionModelImpl : torch::nn::Module
{
    explicit DiffusionModelImpl (const DiffusionModelConfig& config = {});

    /** The condition (B, ceil(Tm/3), 64 or 67) of a mel (B, Tm, 128), without gradient: the music encoder's
        features (BN in train mode for B10), then, for a beat-phase model, each row's tracked beat phase. */
    torch::Tensor musicFeatures (const torch::Tensor& mel, bool batchNormTrainMode = false);

    /** The featurizer for long-form generation: the eval-mode music encoder alone (generateLongForm appends
        pieceFeatures, tracked over the whole piece rather than one window). */
    MusicFeaturizer featurizer();

    /** The per-frame condition that depends on the whole piece: (ceil(frames / 3), 3 or 9) beat (and bar) phase for
        a beat-phase model, undefined otherwise. With `fromFrame` > 0 only the music from trackingContext frames
        before it is tracked (an extension: tracking a whole hour again took 9 s) and the rows before that stay 0.
        Given beats (from the piece's start: a DAW's tempo map, a beat file) are followed instead of found (those
        more than 1 s before the tracked music are dropped); their bars, when not given, come from the beat network.
        `followed`, when not null, gets the grid the rows follow, in seconds from the mel's start (none without beat
       phase). */
    torch::Tensor pieceFeatures (const MelFrames& mel, int fromFrame = 0, const BeatGrid& given = {},
                                 BeatGrid* followed = nullptr);

    /** The beats (and, with a beat network and bar phase, bars) of `frames` mel rows: the beat network decoded when
        the model has one, else librosa's tracker (conditionTracker); `given` beats are kept. */
    BeatGrid findBeats (const float* mel, int frames, BeatGrid given = {});

    /** (frames, 3 or 9): the condition rows of a grid at the motion rate. */
    torch::Tensor beatRows (const BeatGrid& grid, int frames) const;

    /** Motion frames of music tracked before the first frame an extension generates (30 s). */
    static constexpr int trackingContext = 900;

    /** The music encoder's features (B, ceil(Tm/3), 64) alone, without gradient, its mode restored after. */
    torch::Tensor encoderFeatures (const torch::Tensor& mel, bool batchNormTrainMode);

    /** Motion (..., 26) in the space the diffusion runs in (identity without normalization). */
    torch::Tensor normalizeMotion (const torch::Tensor& x) const;

    /** The inverse of normalizeMotion. */
    torch::Tensor denormalizeMotion (const torch::Tensor& x) const;

    /** The trainable parameters (the denoiser's; the music encoder is frozen). */
    std::vector<torch::Tensor> trainableParameters();

    DiffusionModelConfig config;
    GaussianDiffusion diffusion;
    MusicEncoder music_encoder { nullptr };
    Denoiser denoiser { nullptr };
    BeatNet beat_net { nullptr };
};
TORCH_MODULE (DiffusionModel);

/** Loads named tensors (reference keys, optional `module.` prefix) into the model; throws on missing/extra/shape. */
void loadReferenceStateDict (DiffusionModel& model, const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                             const std::string& source);

/** The config implied by a reference state dict's shapes (heads 8, as the reference constructs it). */
DiffusionModelConfig referenceConfigFromTensors (const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                                                 const std::string& source);

/**
    Imports the authors' Diffusion-Conductor checkpoint (the trainer's {encoder, opt_encoder, ep, total_it} .tar,
    or a bare MotionTransformer state_dict), keys with or without `module.`, the `music_encoder.*` keys included.
    The imported model: trainedFrames = min(table, 900) (the reference trains on 900 frames), no guidance.
*/
DiffusionModel importReferenceDiffusion (const std::string& path);

} // namespace ictus
