#include "models/TorchArchive.h"

#include "core/Bytes.h"
#include "ictus/Error.h"
#include "models/Pickle.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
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
        case PickleValue::Kind::tensor:
            out.tensors.emplace_back (key, v.tensor);
            break;
        case PickleValue::Kind::none:
            out.scalars.emplace_back (key, std::monostate {});
            break;
        case PickleValue::Kind::boolean:
            out.scalars.emplace_back (key, v.integer != 0);
            break;
        case PickleValue::Kind::integer:
            out.scalars.emplace_back (key, v.integer);
            break;
        case PickleValue::Kind::real:
            out.scalars.emplace_back (key, v.real);
            break;
        case PickleValue::Kind::string:
            out.scalars.emplace_back (key, v.text);
            break;
        case PickleValue::Kind::global:
            break;
    }
}

/** `count` bytes of the file from `offset` (fewer where it ends). */
std::string readRange (std::ifstream& in, std::uint64_t offset, std::uint64_t count)
{
    std::string bytes (std::size_t (count), '\0');
    in.seekg (std::streamoff (offset));
    in.read (bytes.data(), std::streamsize (count));
    bytes.resize (std::size_t (std::max<std::streamsize> (in.gcount(), 0)));
    return bytes;
}

/** Refuses a zip whose directory declares a record larger than the file could hold (PyTorch stores records
    uncompressed; deflate expands at most about 1032 times). libtorch's reader allocates a record's declared size
    before reading it: a 4 GB "version" record in a 2 KB file was a 4 GB allocation (found by tests/fuzz). A file
    whose directory cannot be found is left to libtorch's reader, which refuses it. */
void checkDeclaredSizes (const std::string& path)
{
    std::error_code error;
    const auto fileSize = std::uint64_t (std::filesystem::file_size (path, error));
    std::ifstream in (path, std::ios::binary);
    if (error || ! in || fileSize < 22)
        return;
    // the end-of-central-directory record: within the last 64 KB + 22 bytes; only it and the directory are read
    const auto tailStart = fileSize - std::min<std::uint64_t> (fileSize, 65536 + 22);
    const auto tail = readRange (in, tailStart, fileSize - tailStart);
    std::size_t end = std::string::npos;
    for (std::size_t at = tail.size() >= 22 ? tail.size() - 22 : 0; tail.size() >= 22; --at)
    {
        if (readLittleEndian (tail, at, 4) == 0x06054b50)
        {
            end = at;
            break;
        }
        if (at == 0)
            break;
    }
    if (end == std::string::npos)
        return;
    const auto count = readLittleEndian (tail, end + 10, 2);
    const auto directoryBytes = readLittleEndian (tail, end + 12, 4),
               directoryStart = readLittleEndian (tail, end + 16, 4);
    if (directoryStart > fileSize || directoryBytes > fileSize - directoryStart)
        return; // zip64 or broken: libtorch's reader decides
    const auto directory = readRange (in, directoryStart, directoryBytes);
    std::size_t at = 0;
    for (std::uint64_t i = 0;
         i < count && directory.size() - at >= 46 && readLittleEndian (directory, at, 4) == 0x02014b50; ++i)
    {
        const auto method = readLittleEndian (directory, at + 10, 2);
        std::uint64_t size = readLittleEndian (directory, at + 24, 4);
        const auto nameBytes = readLittleEndian (directory, at + 28, 2),
                   extraBytes = readLittleEndian (directory, at + 30, 2);
        const auto commentBytes = readLittleEndian (directory, at + 32, 2);
        const auto extra = at + 46 + nameBytes;
        if (size == 0xffffffffu
            && extra + extraBytes <= directory.size()) // zip64: the size is in the 0x0001 extra field
            for (auto e = extra; e + 4 <= extra + extraBytes; e += 4 + readLittleEndian (directory, e + 2, 2))
                if (readLittleEndian (directory, e, 2) == 1 && e + 12 <= directory.size())
                {
                    size = readLittleEndian (directory, e + 4, 8);
                    break;
                }
        const double most = double (fileSize) * (method == 0 ? 1.0 : 1032.0);
        if (double (size) > most)
            throw Error (path, "not a PyTorch zip checkpoint: a record declares " + std::to_string (size)
                                   + " bytes in a file of " + std::to_string (fileSize));
        at = extra + extraBytes + commentBytes;
        if (at > directory.size())
            break;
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
    checkDeclaredSizes (path);
    std::unique_ptr<caffe2::serialize::PyTorchStreamReader> reader;
    try
    {
        reader = std::make_unique<caffe2::serialize::PyTorchStreamReader> (path);
    }
    catch (const std::exception&) // c10::Error, and std::invalid_argument for a version record that is not a number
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
