#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ictus
{

/** A non-tensor leaf of a PyTorch checkpoint: None, a bool, an int, a float or a string. */
using ArchiveScalar = std::variant<std::monostate, bool, int64_t, double, std::string>;

/** The contents of a PyTorch zip checkpoint (torch.save, zip format, pickle protocol 2), flattened.
    Nested dicts, lists and tuples become keys joined by '.' (list items by index), in file order. Every storage is
    mapped to the CPU whatever device it was tagged with; tensors sharing a storage share it here too. */
struct TorchArchive
{
    std::string path;                                           ///< the file it came from
    std::vector<std::pair<std::string, torch::Tensor>> tensors; ///< tensor leaves, in order
    std::vector<std::pair<std::string, ArchiveScalar>> scalars; ///< int, float, string, bool, None leaves, in order

    /** Whether a tensor with this key exists. */
    bool hasTensor (const std::string& key) const;

    /** The tensor with this key; throws ictus::Error naming the file when absent. */
    const torch::Tensor& tensor (const std::string& key) const;

    /** The scalar with this key, or nullptr. */
    const ArchiveScalar* scalar (const std::string& key) const;

    /** The integer scalar with this key; throws ictus::Error when absent or not an int. */
    int64_t integer (const std::string& key) const;

    /** The tensors whose keys start with prefix, with the prefix removed, in order. */
    std::vector<std::pair<std::string, torch::Tensor>> tensorsUnder (const std::string& prefix) const;
};

/** Reads a PyTorch zip checkpoint (a state_dict, or a dict such as Diffusion-Conductor's {encoder, opt_encoder, ep,
    total_it}) without Python. Supports the pickle opcodes torch.save writes for such files (spec §9.4). Throws
    ictus::Error with the path on a missing file, a non-zip (legacy) file, or an unsupported pickle construct. */
TorchArchive readTorchArchive (const std::string& path);

} // namespace ictus
