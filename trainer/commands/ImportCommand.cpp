#include "commands/Commands.h"
#include "ictus/Error.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "models/Importer.h"

#include <cstdio>

namespace ictus::cli
{

namespace
{
void runImport (const std::string& input, const std::string& output)
{
    const auto kind = detectReferenceKind (readTorchArchive (input));
    if (kind == ReferenceKind::unknown)
        throw Error (input, "not one of the authors' checkpoints", "M2S-Net, M2S-GAN or Diffusion-Conductor keys",
                     "other keys");
    if (kind == ReferenceKind::diffusionConductor)
        convertReferenceDiffusion (input, output);
    else
        convertReferenceCheckpoint (input, output);
    const auto written = loadCheckpoint (output);
    std::printf ("imported %s as %s -> %s (sha256 %s)\n", input.c_str(), written.kind.c_str(), output.c_str(),
                 written.contentHash.c_str());
}
} // namespace

void addImportCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("import", "Convert the authors' PyTorch checkpoints (M2S-Net, M2S-GAN, "
                                                  "Diffusion-Conductor) to Ictus checkpoints");
    auto input = std::make_shared<std::string>();
    auto output = std::make_shared<std::string>();
    command->add_option ("file", *input, "The authors' .pt or .tar file")->required()->check (CLI::ExistingFile);
    command->add_option ("--out", *output, "The Ictus checkpoint to write")->required();
    command->callback ([=] { runImport (*input, *output); });
}

} // namespace ictus::cli
