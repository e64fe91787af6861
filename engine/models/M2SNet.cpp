#include "models/M2SNet.h"

#include "ictus/Error.h"

namespace ictus
{

namespace
{
torch::nn::Conv1d pointwise (int64_t cin, int64_t cout)
{
    return torch::nn::Conv1d (torch::nn::Conv1dOptions (cin, cout, 1));
}
} // namespace

M2SNetImpl::M2SNetImpl (bool initReference)
{
    music_encoder = register_module ("music_encoder", MusicEncoder());
    motion_encoder = register_module ("motion_encoder", MotionEncoder());
    fuse_layer = register_module ("fuse_layer",
                                  torch::nn::Sequential (pointwise (128, 64), torch::nn::ReLU(), pointwise (64, 64),
                                                         torch::nn::ReLU(), pointwise (64, 1), torch::nn::Sigmoid()));
    if (initReference)
        kaimingInitReference (*this);
}

torch::Tensor M2SNetImpl::fuse (const torch::Tensor& musicFeatures, const torch::Tensor& motionFeatures)
{
    if (musicFeatures.sizes() != motionFeatures.sizes())
        throw Error ("M2SNet", "music and motion features differ in shape",
                     std::string (c10::str (musicFeatures.sizes())), std::string (c10::str (motionFeatures.sizes())));
    const auto x = torch::cat ({ musicFeatures, motionFeatures }, 2).transpose (1, 2);
    return fuse_layer->forward (x).transpose (1, 2);
}

torch::Tensor M2SNetImpl::forward (const torch::Tensor& mel, const torch::Tensor& motion)
{
    if (mel.dim() != 3 || motion.dim() != 4 || mel.size (1) != 3 * motion.size (1))
        throw Error ("M2SNet", "mel frames must be 3 x motion frames", "(B, 3T, 128) and (B, T, 13, 2)",
                     std::string (c10::str (mel.sizes(), " and ", motion.sizes())));
    return fuse (music_encoder->forward (mel), motion_encoder->forward (motion));
}

} // namespace ictus
