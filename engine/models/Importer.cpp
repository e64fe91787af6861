#include "models/Importer.h"

#include "ictus/Error.h"
#include "models/Checkpoint.h"

#include <regex>
#include <set>

namespace ictus
{

namespace
{
bool startsWith (const std::string& s, const std::string& prefix)
{
    return s.compare (0, prefix.size(), prefix) == 0;
}

bool endsWith (const std::string& s, const std::string& suffix)
{
    return s.size() >= suffix.size() && s.compare (s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/** weight = g * v / ||v||, the norm per output channel over all other dimensions (torch weight_norm, dim 0). */
torch::Tensor foldWeightNorm (const torch::Tensor& g, const torch::Tensor& v)
{
    std::vector<int64_t> dims;
    for (int64_t d = 1; d < v.dim(); ++d)
        dims.push_back (d);
    return v * (g / v.norm (2, dims, true));
}

const torch::Tensor* find (const NamedTensors& tensors, const std::string& key)
{
    for (const auto& [k, t] : tensors)
        if (k == key)
            return &t;
    return nullptr;
}

NamedTensors referenceTensors (const std::string& path, ReferenceKind expected)
{
    const auto archive = readTorchArchive (path);
    const auto kind = detectReferenceKind (archive);
    if (kind != expected)
        throw Error (path, "this is not the authors' " + kindName (expected) + " file", kindName (expected),
                     kindName (kind));
    return normaliseReferenceKeys (archive.tensors);
}
} // namespace

std::string kindName (ReferenceKind kind)
{
    switch (kind)
    {
        case ReferenceKind::m2snet:
            return "m2snet";
        case ReferenceKind::m2sgan:
            return "m2sgan";
        case ReferenceKind::diffusionConductor:
            return "diffusion-conductor";
        case ReferenceKind::unknown:
            break;
    }
    return "unknown";
}

ReferenceKind detectReferenceKind (const TorchArchive& archive)
{
    bool encoder = false;
    for (const auto& [key, t] : archive.tensors)
    {
        if (endsWith (key, "fuse_layer.0.weight"))
            return ReferenceKind::m2snet;
        if (endsWith (key, "noise_BN.weight"))
            return ReferenceKind::m2sgan;
        encoder = encoder || startsWith (key, "encoder.");
    }
    return encoder ? ReferenceKind::diffusionConductor : ReferenceKind::unknown;
}

NamedTensors normaliseReferenceKeys (const NamedTensors& tensors)
{
    static const std::regex alias (R"((^|\.)network\.\d+\.net\.)");
    NamedTensors out;
    for (const auto& [rawKey, t] : tensors)
    {
        const auto key = startsWith (rawKey, "module.") ? rawKey.substr (7) : rawKey;
        if (std::regex_search (key, alias) || endsWith (key, ".weight_v"))
            continue;
        if (! endsWith (key, ".weight_g"))
        {
            out.emplace_back (key, t);
            continue;
        }
        const auto stem = key.substr (0, key.size() - 9);
        const auto* v = find (tensors, rawKey.substr (0, rawKey.size() - 9) + ".weight_v");
        check (v != nullptr, "weight norm: " + key + " has no matching weight_v");
        out.emplace_back (stem + ".weight", foldWeightNorm (t, *v));
    }
    return out;
}

M2SNet importM2SNet (const std::string& path)
{
    M2SNet net (false);
    loadStateDict (*net, referenceTensors (path, ReferenceKind::m2snet), path);
    net->eval();
    return net;
}

M2SGanGenerator importM2SGan (const std::string& path)
{
    M2SGanGenerator generator;
    loadStateDict (*generator, referenceTensors (path, ReferenceKind::m2sgan), path);
    generator->eval();
    return generator;
}

ReferenceKind convertReferenceCheckpoint (const std::string& inputPath, const std::string& outputPath)
{
    const auto kind = detectReferenceKind (readTorchArchive (inputPath));
    const nlohmann::json provenance {
        { "source", { { "file", inputPath }, { "origin", "authors' public PyTorch weights (research use only)" } } }
    };
    Checkpoint checkpoint;
    if (kind == ReferenceKind::m2snet)
        checkpoint = makeCheckpoint ("m2snet", *importM2SNet (inputPath),
                                     { { "architecture", "M2SNet (spec 3.1-3.3)" } }, provenance);
    else if (kind == ReferenceKind::m2sgan)
        checkpoint = makeCheckpoint ("m2sgan", *importM2SGan (inputPath),
                                     { { "architecture", "M2S-GAN generator (spec 9.1)" } }, provenance);
    else
        throw Error (inputPath, "cannot convert this file here", "an authors' M2SNet or M2S-GAN state dict",
                     kindName (kind));
    saveCheckpoint (outputPath, checkpoint);
    return kind;
}

} // namespace ictus
