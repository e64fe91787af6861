#include "models/MusicEncoder.h"

#include "ictus/Error.h"
#include "models/SyncableBatchNorm.h"

namespace ictus
{

namespace
{
torch::nn::Conv2d conv3x3 (int64_t cin, int64_t cout)
{
    return torch::nn::Conv2d (
        torch::nn::Conv2dOptions (cin, cout, 3).stride (1).padding (1).padding_mode (torch::kReflect));
}

torch::nn::MaxPool2d maxPool (int64_t kernel, int64_t strideH, int64_t strideW)
{
    return torch::nn::MaxPool2d (
        torch::nn::MaxPool2dOptions (kernel).stride ({ strideH, strideW }).padding (kernel / 2));
}

using Residual = Conv2dResLayerImpl::Residual;

/** x with one row and one column reflected on each side (PyTorch's reflect padding of 1), built from slices so that
    it keeps x's memory layout (torch's reflection pad returns the default layout, at 10x the time here). */
torch::Tensor reflectOne (const torch::Tensor& x)
{
    const auto H = x.size (2), W = x.size (3);
    const auto rows = torch::cat ({ x.slice (2, 1, 2), x, x.slice (2, H - 2, H - 1) }, 2);
    return torch::cat ({ rows.slice (3, 1, 2), rows, rows.slice (3, W - 2, W - 1) }, 3);
}

/** conv (no padding of its own) of x, reflect-padded by one first where `reflect`, its weight taken in channels-last
    layout: oneDNN then computes in that layout, which BatchNorm, ReLU, the sums and max pooling keep, and which is
    much faster here than the default (max pooling above all: 8x). The values are the same up to float rounding. */
torch::Tensor convolve (const torch::nn::Conv2dImpl& conv, const torch::Tensor& x, bool reflect)
{
    return torch::conv2d (reflect ? reflectOne (x) : x, conv.weight.contiguous (at::MemoryFormat::ChannelsLast),
                          conv.bias);
}
} // namespace

Conv2dResLayerImpl::Conv2dResLayerImpl (int64_t cin, int64_t cout, Residual residualKind) : kind (residualKind)
{
    conv = conv3x3 (cin, cout);
    norm = SyncableBatchNorm2d (cout);
    conv2d_layer = register_module ("conv2d_layer", torch::nn::Sequential (conv, norm, torch::nn::ReLU()));
    if (kind == Residual::projection)
    {
        projection = torch::nn::Conv2d (torch::nn::Conv2dOptions (cin, cout, 1));
        projectionNorm = SyncableBatchNorm2d (cout);
        residual = register_module ("residual", torch::nn::Sequential (projection, projectionNorm));
    }
    check (kind != Residual::identity || cin == cout, "Conv2dResLayer: an identity residual needs cin == cout");
}

torch::Tensor Conv2dResLayerImpl::forward (const torch::Tensor& x)
{
    auto y = channelsLast ? torch::relu (norm->forward (convolve (*conv, x, true))) : conv2d_layer->forward (x);
    if (kind == Residual::identity)
        return y + x;
    if (kind == Residual::projection)
        return y + (channelsLast ? projectionNorm->forward (convolve (*projection, x, false)) : residual->forward (x));
    return y;
}

MusicEncoderImpl::MusicEncoderImpl()
{
    conv1 = register_module ("conv1",
                             torch::nn::Sequential (Conv2dResLayer (1, 16, Residual::none),
                                                    Conv2dResLayer (16, 16, Residual::identity),
                                                    Conv2dResLayer (16, 16, Residual::identity), maxPool (5, 1, 2)));
    conv2 = register_module ("conv2",
                             torch::nn::Sequential (Conv2dResLayer (16, 32, Residual::projection),
                                                    Conv2dResLayer (32, 32, Residual::identity), maxPool (5, 3, 2)));
    conv3 = register_module ("conv3",
                             torch::nn::Sequential (Conv2dResLayer (32, 32, Residual::identity),
                                                    Conv2dResLayer (32, 32, Residual::identity), maxPool (3, 1, 2)));
    conv4 = register_module ("conv4", torch::nn::Sequential (torch::nn::Conv1d (torch::nn::Conv1dOptions (512, 64, 1)),
                                                             SyncableBatchNorm1d (64)));
}

namespace
{
void checkMel (const torch::Tensor& mel)
{
    if (mel.dim() != 3 || mel.size (2) != 128 || mel.size (1) < MusicEncoderImpl::minFrames)
        throw Error ("MusicEncoder", "bad mel shape", "(B, Tm >= 4, 128)", std::string (c10::str (mel.sizes())));
}
} // namespace

torch::Tensor MusicEncoderImpl::forward (const torch::Tensor& mel)
{
    checkMel (mel);
    const auto total = mel.size (1);
    if (is_training() || total <= chunkFrames + 2 * chunkHalo)
        return forwardWhole (mel);
    std::vector<torch::Tensor> pieces;
    for (int64_t start = 0; start < total; start += chunkFrames)
    {
        const auto lo = std::max<int64_t> (0, start - chunkHalo),
                   hi = std::min (total, start + chunkFrames + chunkHalo);
        const auto features = forwardWhole (mel.slice (1, lo, hi));
        const auto first = (start - lo) / 3, count = outputFrames (std::min (chunkFrames, total - start));
        pieces.push_back (features.slice (1, first, first + count));
    }
    return torch::cat (pieces, 1);
}

void MusicEncoderImpl::useChannelsLast (bool on)
{
    for (const auto& m : modules (false))
        if (auto* layer = m->as<Conv2dResLayerImpl>())
            layer->channelsLast = on;
}

torch::Tensor MusicEncoderImpl::forwardWhole (const torch::Tensor& mel)
{
    checkMel (mel);
    auto x = conv3->forward (conv2->forward (conv1->forward (mel.unsqueeze (1))));
    const auto frames = x.size (2);
    x = x.permute ({ 0, 2, 1, 3 }).reshape ({ x.size (0), frames, 512 }).transpose (1, 2);
    return conv4->forward (x).transpose (1, 2);
}

void MusicEncoderImpl::initReference()
{
    kaimingInitReference (*this);
}

int64_t parameterCount (const torch::nn::Module& module)
{
    int64_t count = 0;
    for (const auto& p : module.parameters())
        count += p.numel();
    return count;
}

void kaimingInitReference (torch::nn::Module& module)
{
    torch::NoGradGuard noGrad;
    for (auto& m : module.modules (false))
        if (m->as<torch::nn::Conv1d>() || m->as<torch::nn::Conv2d>() || m->as<torch::nn::Linear>())
            torch::nn::init::kaiming_normal_ (*m->named_parameters (false).find ("weight"), 0.0, torch::kFanOut,
                                              torch::kReLU);
}

} // namespace ictus
