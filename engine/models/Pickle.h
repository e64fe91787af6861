#pragma once

// The pickle machine behind readTorchArchive: internal to the models module (it includes caffe2's zip reader).

#include <caffe2/serialize/inline_container.h>
#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ictus
{

/** One value of the pickle machine. Containers are shared so that memo references see later SETITEMS. */
struct PickleValue
{
    enum class Kind
    {
        none,
        boolean,
        integer,
        real,
        string,
        tuple,
        list,
        dict,
        global,
        tensor
    };
    Kind kind = Kind::none;
    int64_t integer = 0;
    double real = 0.0;
    std::string text; ///< a string, or a global's "module.name"
    std::vector<std::shared_ptr<PickleValue>> items;
    std::vector<std::pair<std::shared_ptr<PickleValue>, std::shared_ptr<PickleValue>>> entries;
    torch::Tensor tensor;
};
using PickleValuePtr = std::shared_ptr<PickleValue>;

/** Runs the pickle of a PyTorch zip checkpoint (its data.pkl, storages read from the archive) and returns its root
    value. Supports the opcodes torch.save writes for state dicts (protocols 2 to 4); throws ictus::Error naming the
    file on anything else. */
PickleValuePtr unpickle (caffe2::serialize::PyTorchStreamReader& reader, const std::string& path);

} // namespace ictus
