#pragma once

// Diffusion models in Ictus's checkpoint format (models/Checkpoint.h), kind "diffusion-conductor": config JSON
// (DiffusionModelConfig), the standard metadata plus the caller's, tensors `music_encoder.*` and `denoiser.*`.

#include "diffusion/DiffusionModel.h"
#include "models/Checkpoint.h"

#include <string>

namespace ictus
{

/** The checkpoint kind of diffusion models. */
inline const char* const diffusionKind = "diffusion-conductor";

/** A checkpoint of the model (the caller may add blobs, e.g. optimizer state, before saving). */
Checkpoint makeDiffusionCheckpoint (const DiffusionModel& model,
                                    const nlohmann::json& extraMetadata = nlohmann::json::object());

/** The model stored in a checkpoint of kind "diffusion-conductor" (strict: every tensor present, shapes equal). */
DiffusionModel diffusionModelFrom (const Checkpoint& checkpoint);

/** A diffusion model as loaded, with a readable id: the checkpoint's name, else "<kind>:<file name>". */
struct LoadedDiffusionModel
{
    DiffusionModel model { nullptr };
    std::string id;
    std::string fileSha256; ///< the SHA-256 of the file's bytes, hex, from the same read
};

/** Loads an Ictus diffusion checkpoint or, recognised by its zip magic, imports an authors' .tar. */
LoadedDiffusionModel loadDiffusionModelWithId (const std::string& path);

/** loadDiffusionModelWithId's model alone. */
DiffusionModel loadDiffusionModel (const std::string& path);

/** Converts an authors' Diffusion-Conductor .tar into an Ictus checkpoint, atomically (for `ictus import`). */
void convertReferenceDiffusion (const std::string& inputPath, const std::string& outputPath);

/** Whether a file starts with the zip magic "PK" (a PyTorch file) rather than an Ictus checkpoint. */
bool isZipFile (const std::string& path);

} // namespace ictus
