#pragma once

// One camera across a long piece: each window's body held at the size of the motion before it, so that windows
// generated one after another do not zoom in and out (the torso's bones would stretch between them).

#include <torch/torch.h>

#include <vector>

namespace ictus
{

/** The torso's width and height per sample (B, 2) of motion (B, T, 26) in model space: the root mean square x and y
    distances of the shoulders and hips from each frame's torso centre, over all frames, in the picture's units
    divided by the motion scale (width and height apart: a camera above or below foreshortens the height only).
    `imageOffset` (26 values, the model's motion mean / motion scale; empty = 0) turns model coordinates into those. */
torch::Tensor torsoSize (const torch::Tensor& motion, const std::vector<float>& imageOffset);

/** x0 (B, T, 26) in model space scaled in the picture about its torso's centre (over frames), x and y apart, so that
    its torsoSize is `size` (B, 2); the motion is otherwise unchanged. */
torch::Tensor holdFraming (const torch::Tensor& x0, const torch::Tensor& size, const std::vector<float>& imageOffset);

} // namespace ictus
