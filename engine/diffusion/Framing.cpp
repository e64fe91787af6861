#include "diffusion/Framing.h"

#include "ictus/Error.h"
#include "data/Skeleton.h"

namespace ictus
{

namespace
{
/** Motion (B, T, 26) in model space as the picture's joints (B, T, 13, 2). */
torch::Tensor picture (const torch::Tensor& motion, const std::vector<float>& imageOffset)
{
    check (motion.dim() == 3 && motion.size (2) == skeleton::numJoints * 2,
           "framing: motion must be (B, T, 26), got " + c10::str (motion.sizes()));
    check (imageOffset.empty() || imageOffset.size() == std::size_t (motion.size (2)),
           "framing: the image offset has " + std::to_string (imageOffset.size()) + " values, not "
               + std::to_string (motion.size (2)));
    const auto p = imageOffset.empty() ? motion : motion + torch::tensor (imageOffset, motion.options());
    return p.reshape ({ motion.size (0), motion.size (1), skeleton::numJoints, 2 });
}

/** The torso of the picture's joints: its centre over frames (B, 1, 1, 2) and its size (B, 2), the rms x and y
    distances of the shoulders and hips from each frame's own torso centre (so that the body's sway and bounce over
    the window, which move the centre, do not count as size). */
std::pair<torch::Tensor, torch::Tensor> torso (const torch::Tensor& joints)
{
    using namespace skeleton;
    const auto t =
        joints.index_select (2, torch::tensor ({ leftShoulder, rightShoulder, leftHip, rightHip }, torch::kInt64));
    return { t.mean ({ 1, 2 }, true), (t - t.mean (2, true)).pow (2).mean ({ 1, 2 }).sqrt() };
}
} // namespace

torch::Tensor torsoSize (const torch::Tensor& motion, const std::vector<float>& imageOffset)
{
    return torso (picture (motion, imageOffset)).second;
}

torch::Tensor holdFraming (const torch::Tensor& x0, const torch::Tensor& size, const std::vector<float>& imageOffset)
{
    check (size.dim() == 2 && size.size (0) == x0.size (0) && size.size (1) == 2,
           "framing: a width and a height per sample needed, got " + c10::str (size.sizes()));
    const auto joints = picture (x0, imageOffset);
    const auto [centre, current] = torso (joints);
    const auto scale = size.to (x0.dtype()) / current.clamp_min (1e-6);
    const auto held = (joints - centre) * scale.view ({ -1, 1, 1, 2 }) + centre;
    return x0 + (held - joints).reshape (x0.sizes());
}

} // namespace ictus
