#include "diffusion/DiffusionCheckpoint.h"

#include "core/Sha256.h"
#include "ictus/Error.h"

#include <fstream>

namespace ictus
{

Checkpoint makeDiffusionCheckpoint (const DiffusionModel& model, const nlohmann::json& extraMetadata)
{
    return makeCheckpoint (diffusionKind, *model, model->config.toJson(), extraMetadata);
}

DiffusionModel diffusionModelFrom (const Checkpoint& checkpoint)
{
    check (checkpoint.kind == diffusionKind, checkpoint.path + ": a '" + checkpoint.kind
                                                 + "' checkpoint, not a diffusion model (kind '" + diffusionKind
                                                 + "')");
    DiffusionModelConfig config;
    try
    {
        config = DiffusionModelConfig::fromJson (checkpoint.config);
    }
    catch (const nlohmann::json::exception& e)
    {
        throw Error (checkpoint.path, std::string ("bad diffusion config: ") + e.what());
    }
    DiffusionModel model (config);
    loadModule (*model, checkpoint);
    model->eval();
    return model;
}

bool isZipFile (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot be read");
    char magic[2] = {};
    in.read (magic, 2);
    return in && magic[0] == 'P' && magic[1] == 'K';
}

LoadedDiffusionModel loadDiffusionModelWithId (const std::string& path)
{
    const auto name = path.substr (path.find_last_of ('/') + 1);
    if (isZipFile (path))
        return { importReferenceDiffusion (path), std::string (diffusionKind) + ":" + name, fileSha256 (path) };
    const auto file = readCheckpointFile (path); // read once: its hash is the model's identity
    const auto checkpoint = checkpointFromBytes (file, path, diffusionKind);
    const auto id = checkpoint.metadata.is_object() && checkpoint.metadata.contains ("name")
                            && checkpoint.metadata["name"].is_string()
                        ? checkpoint.metadata["name"].get<std::string>()
                        : std::string();
    return { diffusionModelFrom (checkpoint), id.empty() ? std::string (diffusionKind) + ":" + name : id,
             sha256Hex (file) };
}

DiffusionModel loadDiffusionModel (const std::string& path)
{
    return loadDiffusionModelWithId (path).model;
}

void convertReferenceDiffusion (const std::string& inputPath, const std::string& outputPath)
{
    auto model = importReferenceDiffusion (inputPath);
    nlohmann::json meta = { { "source", inputPath.substr (inputPath.find_last_of ('/') + 1) },
                            { "imported_from", "viiika/Diffusion-Conductor trainer checkpoint" },
                            { "faithful", { { "B2_trained_frames", model->config.trainedFrames } } } };
    auto checkpoint = makeDiffusionCheckpoint (model, meta);
    saveCheckpoint (outputPath, checkpoint);
}

} // namespace ictus
