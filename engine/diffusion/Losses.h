#pragma once

// The diffusion-stage losses (spec §6) and one training step of the denoiser, with the reference's weights as
// defaults and a switch per reference bug that affects training (spec §10: B1, B4, B10; B2 is a sampling switch).

#include "diffusion/Denoiser.h"
#include "diffusion/GaussianDiffusion.h"
#include "diffusion/SampleDraws.h"

#include <functional>

namespace ictus
{

/** Sign of the elbow/wrist velocity term. */
enum class ElbowSign
{
    code, ///< the reference code: L -= w clamp(E, -c, c), i.e. it rewards elbow/wrist speed (B8)
    paper ///< a penalty as the paper presents its extra terms: L += w clamp(E, -c, c)
};

/** Loss weights (reference values as defaults, spec §6). */
struct LossWeights
{
    double reconstruction = 1.0;
    double feature = 1e-6; ///< L1 between frozen motion-encoder features of prediction and target
    double velocity = 0.1;
    double elbow = 0.1;
    double elbowClamp = 2e-4;
    double head = 0.1;
    double bone = 0.0; ///< not in the reference: the 12 drawn limbs' lengths in the predicted x0 against the target's
    double boneBelow = 1.0; ///< the bone term only for samples whose noise level t / T lies below this (1: all)
    ElbowSign elbowSign = ElbowSign::code;
};

/** Faithful (reference) versus fixed behaviour per reference bug; fixed is the default. */
struct TrainingSwitches
{
    bool faithfulMask60 = false;           ///< B1: mask and attention keys keep only the first 60 frames
    bool faithfulFrameDropout = false;     ///< B4: zero single frames' music with p, instead of whole samples
    bool faithfulEncoderBatchNorm = false; ///< B10: music-encoder BatchNorm in train mode (batch stats, drift)
    double conditionDropout = 0.1;         ///< rate of whole-sample (fixed) or per-frame (faithful) dropout
};

/** The loss terms of one step, each a scalar tensor (total carries the gradient). */
struct LossTerms
{
    torch::Tensor total, reconstruction, feature, velocity, elbow, head, bone, mse;
};

/** The frozen ST-GCN motion encoder used by the feature loss: motion (B, T, 26) -> features (any shape). */
using MotionFeatureFn = std::function<torch::Tensor (const torch::Tensor&)>;

/** Index groups in the 26 flattened dimensions (spec §5): head joints 0-4, "elbow" = joints 7-10. */
torch::Tensor headDims();
torch::Tensor elbowDims();

/** Per-frame lengths of the 12 drawn limbs of motion (B, T, 26): (B, T, 12), differentiable everywhere. */
torch::Tensor limbLengths (const torch::Tensor& motion);

/** The §6 terms for a prediction of x0; mask (B, T) of 0/1 for the reconstruction MSE (undefined = all). limbSpace
    maps the diffused motion to coordinates (up to one scale) for the bone term; empty: it is in coordinates.
    boneRows (B) of 0/1: the samples the bone term averages over (undefined = all; none: the term is 0). */
LossTerms diffusionLosses (const torch::Tensor& pred, const torch::Tensor& x0, const torch::Tensor& mask,
                           const LossWeights& weights, const MotionFeatureFn& features = {},
                           const MotionFeatureFn& limbSpace = {}, const torch::Tensor& boneRows = {});

/** Everything one training step needs besides the model and the batch. */
struct TrainingStepOptions
{
    LossWeights weights;
    TrainingSwitches switches;
    MotionFeatureFn motionFeatures;    ///< empty: the feature term is 0
    MotionFeatureFn
        limbSpace; ///< normalized motion -> coordinates / scale, where limbs have lengths (empty: raw motion)
    double contextDropout = 1.0 / 3.0; ///< a context model (contextFrames > 0): the share of samples given no frames
    std::vector<uint64_t>
        sampleKeys; ///< one per sample: its draws from its own key (Batch::keys); empty: all from the generator
};

/** For a context model, the frames each sample is given clean: (B, T) of 0/1, the first K_b frames of sample b, where
    K_b is 0 with probability `dropout` and otherwise uniform in 1..min(contextFrames, T - 1). */
torch::Tensor drawGivenFrames (int64_t batch, int64_t frames, int contextFrames, double dropout, torch::Generator& gen);

/** The same with one row per sample of draws. */
torch::Tensor drawGivenFrames (int64_t frames, int contextFrames, double dropout, SampleDraws& draws);

/** Applies the dropout of the switches to music features (B, T, F) with the generator. */
torch::Tensor dropCondition (const torch::Tensor& features, const TrainingSwitches& switches, torch::Generator& gen);

/** The same with one row per sample of draws. */
torch::Tensor dropCondition (const torch::Tensor& features, const TrainingSwitches& switches, SampleDraws& draws);

/**
    One training forward pass: t ~ U{0..T-1}, noise, x_t, the prediction from music features (B, T, 64) (already
    computed by the music encoder, see DiffusionModel::musicFeatures), and the loss terms. Call total.backward().
    A context model is given each sample's leading frames clean (drawGivenFrames); their x0 error is not a loss.
    The draws come from gen, or from each sample's key where options.sampleKeys is set.
*/
LossTerms trainingStep (Denoiser& denoiser, const GaussianDiffusion& diffusion, const torch::Tensor& x0,
                        const torch::Tensor& musicFeatures, const TrainingStepOptions& options, torch::Generator& gen);

/** The same with every random draw taken from draws (one row per sample). */
LossTerms trainingStep (Denoiser& denoiser, const GaussianDiffusion& diffusion, const torch::Tensor& x0,
                        const torch::Tensor& musicFeatures, const TrainingStepOptions& options, SampleDraws& draws);

} // namespace ictus
