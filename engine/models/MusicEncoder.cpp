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
} // namespace

Conv2dResLayerImpl::Conv2dResLayerImpl (int64_t cin, int64_t cout, Residual residualKind) : kind (residualKind)
{
    conv2d_layer = register_module (
        "conv2d_layer", torch::nn::Sequential (conv3x3 (cin, cout), SyncableBatchNorm2d (cout), torch::nn::ReLU()));
    if (kind == Residual::projection)
        residual = register_module ("residual",
                                    torch::nn::Sequential (torch::nn::Conv2d (torch::nn::Conv2dOptions (cin, cout, 1)),
                                                           SyncableBatchNorm2d (cout)));
    check (kind != Residual::identity || cin == cout, "Conv2dResLayer: an identity residual needs cin == cout");
}

torch::Tensor Conv2dResLayerImpl::forward (const torch::Tensor& x)
{
    auto y = conv2d_layer->forward (x);
    if (kind == Residual::identity)
        return y + x;
    if (kind == Residual::projection)
        return y + residual->forward (x);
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
