#pragma once

#include "models/SyncableBatchNorm.h"

#include <torch/torch.h>

namespace ictus
{

/** Conv2dResLayer (spec §3.1): reflect-padded 3x3 conv + BN + ReLU, plus no / identity / 1x1 conv + BN residual.
    Parameter names follow the reference: `conv2d_layer.{0,1}` and, for the 1x1 residual, `residual.{0,1}`. */
class Conv2dResLayerImpl : public torch::nn::Module
{
public:
    /** What the residual branch is. */
    enum class Residual
    {
        none,
        identity,
        projection
    };

    /** A layer from cin to cout channels with the given residual kind. */
    Conv2dResLayerImpl (int64_t cin, int64_t cout, Residual residualKind);

    /** (B, cin, H, W) -> (B, cout, H, W); H and W must be at least 2 (reflect padding). */
    torch::Tensor forward (const torch::Tensor& x);

    /** Convolutions in channels-last layout (MusicEncoderImpl::useChannelsLast); false: the reference's own ops. */
    bool channelsLast = false;

private:
    Residual kind;
    torch::nn::Sequential conv2d_layer { nullptr }; ///< conv, norm, ReLU (channels-last: called one by one)
    torch::nn::Sequential residual { nullptr };     ///< projection, projectionNorm
    torch::nn::Conv2d conv { nullptr }, projection { nullptr };
    SyncableBatchNorm norm { nullptr }, projectionNorm { nullptr };
};
TORCH_MODULE (Conv2dResLayer);

/** The contrastive stage's music encoder (spec §3.1): (B, Tm, 128) mel -> (B, ceil(Tm/3), 64), 71,104 parameters.
    Music feature frame t lines up with motion frame t. Parameter and buffer names equal the reference state_dict
    keys (`conv1.0.conv2d_layer.0.weight`, ..., `conv4.1.running_var`). */
class MusicEncoderImpl : public torch::nn::Module
{
public:
    /** The fewest mel frames the encoder accepts (reflect padding needs 2 rows after the stride-3 pool). */
    static constexpr int64_t minFrames = 4;

    /** Builds the encoder with PyTorch's default initialisation. */
    MusicEncoderImpl();

    /** Mel frames per piece when a long input is encoded in eval mode (a multiple of 3), and the context each
        piece gets on both sides (the receptive field is +-18 mel frames, so results equal a whole-input pass). */
    static constexpr int64_t chunkFrames = 1800, chunkHalo = 48;

    /** (B, Tm, 128) mel in [0, 1] -> (B, ceil(Tm/3), 64) features. Throws ictus::Error on a bad shape. In eval mode
        inputs longer than chunkFrames are encoded piecewise with chunkHalo context (same result, bounded memory);
        in train mode always whole (BatchNorm batch statistics). */
    torch::Tensor forward (const torch::Tensor& mel);

    /** Computes in channels-last layout (on), about twice as fast on a CPU (a minute of mel 0.18 s instead of 0.32-0.43 s
        on two cores, bench_models), the features within float rounding (~1e-6) of the reference's; off (the default): the
        reference's ops in its layout, bit-exact. Either way the same parameters, training and checkpoints. */
    void useChannelsLast (bool on);

    /** The same as forward, always in one pass over the whole input. */
    torch::Tensor forwardWhole (const torch::Tensor& mel);

    /** The number of feature frames for Tm mel frames: ceil(Tm / 3). */
    static int64_t outputFrames (int64_t melFrames) { return (melFrames + 2) / 3; }

    /** Applies the reference init_weight (kaiming_normal_, fan_out, relu) to every conv weight (spec §3.3). */
    void initReference();

private:
    torch::nn::Sequential conv1 { nullptr }, conv2 { nullptr }, conv3 { nullptr }, conv4 { nullptr };
};
TORCH_MODULE (MusicEncoder);

/** The number of elements over all registered parameters of a module (learnable ones only). */
int64_t parameterCount (const torch::nn::Module& module);

/** Applies kaiming_normal_ (mode fan_out, nonlinearity relu) to every Conv1d/Conv2d/Linear weight under a module. */
void kaimingInitReference (torch::nn::Module& module);

} // namespace ictus
