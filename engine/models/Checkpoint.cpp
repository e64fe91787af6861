#include "models/Checkpoint.h"

#include "core/AtomicFile.h"
#include "core/Bytes.h"
#include "ictus/Error.h"
#include "core/Sha256.h"
#include "models/ConfigJson.h"
#include "ictus/Types.h"

#include <cstring>
#include <cerrno>
#include <fstream>
#include <map>
#include <sstream>

namespace ictus
{

namespace
{
constexpr char magic[8] = { 'I', 'C', 'T', 'U', 'S', 'C', 'K', 'P' };
constexpr size_t prologueBytes = 20;
constexpr size_t alignment = 64;

const std::map<std::string, torch::ScalarType>& dtypes()
{
    static const std::map<std::string, torch::ScalarType> table {
        { "float32", torch::kFloat },     { "float64", torch::kDouble }, { "float16", torch::kHalf },
        { "bfloat16", torch::kBFloat16 }, { "int64", torch::kLong },     { "int32", torch::kInt },
        { "int16", torch::kShort },       { "int8", torch::kChar },      { "uint8", torch::kByte },
        { "bool", torch::kBool }
    };
    return table;
}

std::string dtypeName (torch::ScalarType type)
{
    for (const auto& [name, t] : dtypes())
        if (t == type)
            return name;
    throw Error ("saveCheckpoint: unsupported tensor dtype " + std::string (c10::toString (type)));
}

size_t aligned (size_t n)
{
    return (n + alignment - 1) / alignment * alignment;
}

void appendAligned (std::string& data, const void* bytes, size_t n, nlohmann::json& entry)
{
    data.resize (aligned (data.size()), '\0');
    entry["offset"] = data.size();
    entry["bytes"] = n;
    data.append (static_cast<const char*> (bytes), n);
}

std::string hashOf (const nlohmann::json& header, const std::string& data)
{
    return sha256Hex (header.dump() + data);
}

} // namespace

std::string readCheckpointFile (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot open checkpoint");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

namespace
{
nlohmann::json parseHeader (const std::string& file, const std::string& path)
{
    if (file.size() < prologueBytes || std::memcmp (file.data(), magic, sizeof (magic)) != 0)
        throw Error (path, "not an Ictus checkpoint (bad magic)");
    const auto version = readLittleEndian (file, 8, 4);
    if (version > Checkpoint::formatVersion)
        throw Error (path, "checkpoint format is newer than this build reads",
                     "version <= " + std::to_string (Checkpoint::formatVersion), std::to_string (version));
    const auto headerBytes = readLittleEndian (file, 12, 8);
    if (headerBytes > file.size() - prologueBytes)
        throw Error (path, "truncated checkpoint (header)", std::to_string (headerBytes) + " header bytes",
                     std::to_string (file.size() - prologueBytes));
    try
    {
        return nlohmann::json::parse (file.begin() + long (prologueBytes),
                                      file.begin() + long (prologueBytes + headerBytes));
    }
    catch (const nlohmann::json::exception& e)
    {
        throw Error (path, std::string ("corrupt checkpoint header: ") + e.what());
    }
}

torch::Tensor readTensor (const nlohmann::json& entry, const std::string& data, const std::string& path)
{
    const auto name = entry.at ("name").get<std::string>();
    const auto type = dtypes().find (entry.at ("dtype").get<std::string>());
    if (type == dtypes().end())
        throw Error (path, "tensor " + name + " has an unknown dtype");
    std::vector<int64_t> shape;
    for (const auto& d : entry.at ("shape"))
        shape.push_back (wholeNumber<int64_t> (d, path + ": tensor " + name + "'s shape"));
    const auto offset = wholeNumber<size_t> (entry.at ("offset"), path + ": tensor " + name + "'s offset");
    const auto bytes = wholeNumber<size_t> (entry.at ("bytes"), path + ": tensor " + name + "'s size");
    // The size the shape implies, checked against the data section before anything is allocated.
    size_t implied = c10::elementSize (type->second);
    for (const auto d : shape)
        if (d < 0 || (d > 0 && implied > data.size() / size_t (d)))
            throw Error (path, "tensor " + name + " has a shape that does not fit the data section");
        else
            implied *= size_t (d);
    if (bytes != implied || offset > data.size() || bytes > data.size() - offset)
        throw Error (path, "tensor " + name + " lies outside the data section or has the wrong size");
    auto t = torch::empty (shape, torch::TensorOptions().dtype (type->second));
    if (bytes > 0)
        std::memcpy (t.data_ptr(), data.data() + offset, bytes);
    return t;
}
} // namespace

const torch::Tensor& Checkpoint::tensor (const std::string& name) const
{
    for (const auto& [key, t] : tensors)
        if (key == name)
            return t;
    throw Error (path.empty() ? "checkpoint" : path, "no tensor named '" + name + "'");
}

NamedTensors Checkpoint::tensorsUnder (const std::string& prefix) const
{
    NamedTensors out;
    for (const auto& [key, t] : tensors)
        if (key.compare (0, prefix.size(), prefix) == 0)
            out.emplace_back (key.substr (prefix.size()), t);
    return out;
}

bool Checkpoint::hasBlob (const std::string& name) const
{
    for (const auto& [key, b] : blobs)
        if (key == name)
            return true;
    return false;
}

const std::string& Checkpoint::blob (const std::string& name) const
{
    for (const auto& [key, b] : blobs)
        if (key == name)
            return b;
    throw Error (path.empty() ? "checkpoint" : path, "no blob named '" + name + "'");
}

void Checkpoint::setBlob (const std::string& name, std::string bytes)
{
    for (auto& [key, b] : blobs)
        if (key == name)
        {
            b = std::move (bytes);
            return;
        }
    blobs.emplace_back (name, std::move (bytes));
}

nlohmann::json standardMetadata()
{
    return { { "mel",
               { { "sample_rate", layout::sampleRate },
                 { "n_fft", 2048 },
                 { "hop_length", 256 },
                 { "n_mels", layout::melBins },
                 { "fps", layout::melFps },
                 { "db_range", 80 },
                 { "frequency_axis", "flipped: row 0 = highest band" } } },
             { "motion",
               { { "fps", layout::motionFps },
                 { "joints", layout::joints },
                 { "coords", layout::coords },
                 { "layout", "COCO-13: nose, l-eye, r-eye, l-ear, r-ear, l-shoulder, r-shoulder, l-elbow, r-elbow, "
                             "l-wrist, r-wrist, l-hip, r-hip" },
                 { "coordinates", "image convention (y down), normalised as ConductorMotion100" } } } };
}

Checkpoint makeCheckpoint (const std::string& kind, const torch::nn::Module& module, nlohmann::json config,
                           const nlohmann::json& extraMetadata)
{
    Checkpoint c;
    c.kind = kind;
    c.config = std::move (config);
    c.metadata = standardMetadata();
    c.metadata.merge_patch (extraMetadata);
    for (const auto& [key, t] : stateDict (module))
        c.tensors.emplace_back (key, t.detach().clone());
    return c;
}

void saveCheckpoint (const std::string& path, Checkpoint& checkpoint)
{
    check (! checkpoint.kind.empty(), path + ": a checkpoint needs a kind");
    nlohmann::json header { { "format_version", Checkpoint::formatVersion },
                            { "kind", checkpoint.kind },
                            { "config", checkpoint.config },
                            { "metadata", checkpoint.metadata },
                            { "tensors", nlohmann::json::array() },
                            { "blobs", nlohmann::json::array() } };
    std::string data;
    for (const auto& [name, t] : checkpoint.tensors)
    {
        const auto cpu = t.detach().to (torch::kCPU).contiguous();
        nlohmann::json entry { { "name", name },
                               { "dtype", dtypeName (cpu.scalar_type()) },
                               { "shape", cpu.sizes().vec() } };
        appendAligned (data, cpu.data_ptr(), size_t (cpu.nbytes()), entry);
        header["tensors"].push_back (entry);
    }
    for (const auto& [name, bytes] : checkpoint.blobs)
    {
        nlohmann::json entry { { "name", name } };
        appendAligned (data, bytes.data(), bytes.size(), entry);
        header["blobs"].push_back (entry);
    }
    header["data_bytes"] = data.size();
    checkpoint.contentHash = hashOf (header, data);
    header["sha256"] = checkpoint.contentHash;
    const auto headerText = header.dump();
    std::string prologue (magic, sizeof (magic));
    appendLittleEndian (prologue, Checkpoint::formatVersion, 4);
    appendLittleEndian (prologue, headerText.size(), 8);
    writeFileAtomically (path,
                         [&] (const std::string& temp)
                         {
                             errno = 0;
                             std::ofstream out (temp, std::ios::binary);
                             out << prologue << headerText << data;
                             out.close();
                             if (! out)
                                 throw Error (path, std::string ("cannot write the checkpoint: ")
                                                        + (errno != 0 ? std::strerror (errno) : "write failed"));
                         });
}

Checkpoint loadCheckpoint (const std::string& path, const std::string& expectedKind)
{
    return checkpointFromBytes (readCheckpointFile (path), path, expectedKind);
}

Checkpoint checkpointFromBytes (const std::string& file, const std::string& path, const std::string& expectedKind)
{
    auto header = parseHeader (file, path);
    Checkpoint c;
    c.path = path;
    try
    {
        const auto dataStart = prologueBytes + readLittleEndian (file, 12, 8);
        const auto dataBytes = wholeNumber<size_t> (header.at ("data_bytes"), path + ": data_bytes");
        if (file.size() - dataStart < dataBytes)
            throw Error (path, "truncated checkpoint (data)", std::to_string (dataBytes) + " data bytes",
                         std::to_string (file.size() - dataStart));
        const auto data = file.substr (dataStart, dataBytes);
        c.contentHash = header.at ("sha256").get<std::string>();
        header.erase ("sha256");
        if (hashOf (header, data) != c.contentHash)
            throw Error (path, "content hash mismatch: the checkpoint is corrupted");
        c.kind = header.at ("kind").get<std::string>();
        c.config = header.at ("config");
        c.metadata = header.at ("metadata");
        for (const auto& entry : header.at ("tensors"))
            c.tensors.emplace_back (entry.at ("name").get<std::string>(), readTensor (entry, data, path));
        for (const auto& entry : header.at ("blobs"))
        {
            const auto offset = wholeNumber<size_t> (entry.at ("offset"), path + ": a blob's offset");
            const auto bytes = wholeNumber<size_t> (entry.at ("bytes"), path + ": a blob's size");
            check (offset <= data.size() && bytes <= data.size() - offset,
                   path + ": a blob lies outside the data section");
            c.blobs.emplace_back (entry.at ("name").get<std::string>(), data.substr (offset, bytes));
        }
    }
    catch (const nlohmann::json::exception& e)
    {
        throw Error (path, std::string ("malformed checkpoint header: ") + e.what());
    }
    if (! expectedKind.empty() && c.kind != expectedKind)
        throw Error (path, "wrong checkpoint kind", expectedKind, c.kind);
    return c;
}

void loadModule (torch::nn::Module& module, const Checkpoint& checkpoint, const std::string& prefix)
{
    loadStateDict (module, checkpoint.tensorsUnder (prefix), checkpoint.path.empty() ? "checkpoint" : checkpoint.path);
}

std::string archiveToBlob (torch::serialize::OutputArchive& archive)
{
    std::ostringstream out;
    archive.save_to (out);
    return out.str();
}

void blobToArchive (const std::string& blob, torch::serialize::InputArchive& archive)
{
    std::istringstream in (blob);
    archive.load_from (in);
}

} // namespace ictus
