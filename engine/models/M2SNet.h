#pragma once

#include "models/MotionEncoder.h"
#include "models/MusicEncoder.h"

namespace ictus
{

/** M2S-Net (spec §3.3): music and motion encoders plus the fuse head giving a per-frame sync probability.
    162,287 parameters; names equal the reference keys: `music_encoder.*`, `motion_encoder.*`,
    `fuse_layer.{0,2,4}.*`. */
class M2SNetImpl : public torch::nn::Module
{
public:
    /** Builds the network; initReference applies the reference init_weight (kaiming fan_out relu on conv/linear). */
    explicit M2SNetImpl (bool initReference = true);

    /** mel (B, 3T, 128) and motion (B, T, 13, 2) -> (B, T, 1) sync probabilities. Throws ictus::Error on a mismatch. */
    torch::Tensor forward (const torch::Tensor& mel, const torch::Tensor& motion);

    /** The fuse head alone: music (B, T, 64) and motion (B, T, 64) features -> (B, T, 1). */
    torch::Tensor fuse (const torch::Tensor& musicFeatures, const torch::Tensor& motionFeatures);

    MusicEncoder music_encoder { nullptr };   ///< spec §3.1
    MotionEncoder motion_encoder { nullptr }; ///< spec §3.2
    torch::nn::Sequential fuse_layer { nullptr };
};
TORCH_MODULE (M2SNet);

} // namespace ictus
