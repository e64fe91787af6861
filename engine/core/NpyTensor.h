#pragma once

#include "core/Npy.h"

#include <torch/types.h>

namespace ictus
{

/** An .npy array as a tensor of its own type (copied, so it outlives the file mapping). */
torch::Tensor toTensor (const NpyArray& array);

/** Reads an .npy file straight into a tensor. */
torch::Tensor readNpyTensor (const std::string& path);

/** Writes a float32, float64 or int64 tensor as .npy (made contiguous first). */
void writeNpyTensor (const std::string& path, const torch::Tensor& tensor);

} // namespace ictus
