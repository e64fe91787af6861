#pragma once

#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

namespace ictus
{

/** Named tensors in order, as a state_dict: parameters then buffers, keys joined by '.'. */
using NamedTensors = std::vector<std::pair<std::string, torch::Tensor>>;

/** A module's parameters and buffers by their full names, in registration order (the reference state_dict order
    up to parameters-before-buffers within each submodule). */
NamedTensors stateDict (const torch::nn::Module& module);

/** Copies named tensors into a module's parameters and buffers. Strict: every key of the module must be present and
    no extra key allowed, shapes must match; otherwise ictus::Error naming `source` and listing the offending keys. */
void loadStateDict (torch::nn::Module& module, const NamedTensors& tensors, const std::string& source);

} // namespace ictus
