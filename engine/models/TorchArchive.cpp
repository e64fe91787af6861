#include "models/TorchArchive.h"

#include "core/Error.h"
#include "models/Pickle.h"

#include <filesystem>
#include <memory>

namespace ictus
{

namespace
{
std::string keyText (const PickleValue& key)
{
    if (key.kind == PickleValue::Kind::integer)
        return std::to_string (key.integer);
    return key.text;
}

std::string joined (const std::string& prefix, const std::string& key)
{
    return prefix.empty() ? key : prefix + "." + key;
}

void flatten (const PickleValue& v, const std::string& key, TorchArchive& out)
{
    switch (v.kind)
    {
        case PickleValue::Kind::dict:
            for (const auto& [k, item] : v.entries)
                flatten (*item, joined (key, keyText (*k)), out);
            break;
        case PickleValue::Kind::list:
        case PickleValue::Kind::tuple:
            for (size_t i = 0; i < v.items.size(); ++i)
                flatten (*v.items[i], joined (key, std::to_string (i)), out);
            break;
        case PickleValue::Kind::tensor: out.tensors.emplace_back (key, v.tensor); break;
        case PickleValue::Kind::none: out.scalars.emplace_back (key, std::monostate {}); break;
        case PickleValue::Kind::boolean: out.scalars.emplace_back (key, v.integer != 0); break;
        case PickleValue::Kind::integer: out.scalars.emplace_back (key, v.integer); break;
        case PickleValue::Kind::real: out.scalars.emplace_back (key, v.real); break;
        case PickleValue::Kind::string: out.scalars.emplace_back (key, v.text); break;
        case PickleValue::Kind::global: break;
    }
}
} // namespace

bool TorchArchive::hasTensor (const std::string& key) const
{
    for (const auto& [name, t] : tensors)
        if (name == key)
            return true;
    return false;
}

const torch::Tensor& TorchArchive::tensor (const std::string& key) const
{
    for (const auto& [name, t] : tensors)
        if (name == key)
            return t;
    throw Error (path, "no tensor named '" + key + "'");
}

const ArchiveScalar* TorchArchive::scalar (const std::string& key) const
{
    for (const auto& [name, s] : scalars)
        if (name == key)
            return &s;
    return nullptr;
}

int64_t TorchArchive::integer (const std::string& key) const
{
    const auto* s = scalar (key);
    if (s == nullptr || ! std::holds_alternative<int64_t> (*s))
        throw Error (path, "no integer named '" + key + "'");
    return std::get<int64_t> (*s);
}

std::vector<std::pair<std::string, torch::Tensor>> TorchArchive::tensorsUnder (const std::string& prefix) const
{
    std::vector<std::pair<std::string, torch::Tensor>> out;
    for (const auto& [name, t] : tensors)
        if (name.compare (0, prefix.size(), prefix) == 0)
            out.emplace_back (name.substr (prefix.size()), t);
    return out;
}

TorchArchive readTorchArchive (const std::string& path)
{
    if (! std::filesystem::is_regular_file (path))
        throw Error (path, "no such file");
    std::unique_ptr<caffe2::serialize::PyTorchStreamReader> reader;
    try
    {
        reader = std::make_unique<caffe2::serialize::PyTorchStreamReader> (path);
    }
    catch (const c10::Error&)
    {
        throw Error (path, "not a PyTorch zip checkpoint (torch.save with the zip format, PyTorch >= 1.6)");
    }
    TorchArchive archive;
    archive.path = path;
    try
    {
        flatten (*unpickle (*reader, path), {}, archive);
    }
    catch (const c10::Error& e)
    {
        throw Error (path, std::string ("unreadable record: ") + e.what_without_backtrace());
    }
    return archive;
}

} // namespace ictus
