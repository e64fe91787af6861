// Fuzzes loading a model file as the plugin and `ictus generate` do (Conductor::load): Ictus checkpoints
// (models/Checkpoint: magic, header JSON, tensor index, content hash, then the model's config and tensors) and, by
// their zip magic, the authors' Diffusion-Conductor files. An input whose first byte is odd is taken as a header
// JSON, a NUL and a data section, and given a valid prologue and content hash, so that mutations reach the code past
// the hash check.

#include "FuzzSupport.h"

#include "ictus/Conductor.h"
#include "models/Checkpoint.h"
#include "core/Sha256.h"

#include <cstring>

namespace
{

std::string withValidHash (const std::string& body)
{
    const auto split = body.find ('\0');
    const auto headerText = body.substr (0, split);
    const auto data = split == std::string::npos ? std::string() : body.substr (split + 1);
    auto header = nlohmann::json::parse (headerText, nullptr, false);
    if (header.is_discarded() || ! header.is_object())
        return body;
    header.erase ("sha256");
    header["sha256"] = ictus::sha256Hex (header.dump() + data);
    const auto text = header.dump();
    std::string file ("ICTUSCKP", 8);
    for (int i = 0; i < 4; ++i)
        file.push_back (char ((ictus::Checkpoint::formatVersion >> (8 * i)) & 0xff));
    for (int i = 0; i < 8; ++i)
        file.push_back (char ((std::uint64_t (text.size()) >> (8 * i)) & 0xff));
    return file + text + data;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    std::string bytes (reinterpret_cast<const char*> (data), size);
    if (size > 0 && (data[0] & 1) != 0)
        bytes = withValidHash (bytes.substr (1));
    const auto path = ictus::fuzz::writeScratch (bytes.data(), bytes.size(), ".ictus");
    ictus::fuzz::expectSuccessOrRefusal (
        [&]
        {
            const auto conductor = ictus::Conductor::load (path);
            (void) conductor->info();
        });
    ictus::fuzz::expectSuccessOrRefusal ([&] { (void) ictus::loadCheckpoint (path); });
    return 0;
}
