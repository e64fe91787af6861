#include "commands/Commands.h"
#include "models/Checkpoint.h"

#include <cstdio>
#include <iostream>

namespace ictus::cli
{

namespace
{
void printInfo (const std::string& path, bool json)
{
    const auto checkpoint = loadCheckpoint (path);
    nlohmann::json out = { { "path", path }, { "kind", checkpoint.kind }, { "sha256", checkpoint.contentHash },
                           { "config", checkpoint.config }, { "metadata", checkpoint.metadata } };
    int64_t parameters = 0;
    for (const auto& [name, tensor] : checkpoint.tensors)
        parameters += tensor.numel();
    out["tensors"] = checkpoint.tensors.size();
    out["tensor_elements"] = parameters;
    std::vector<std::string> blobs;
    for (const auto& blob : checkpoint.blobs)
        blobs.push_back (blob.first);
    out["blobs"] = blobs;
    std::cout << (json ? out.dump() : out.dump (2)) << std::endl;
}

void stripCheckpoint (const std::string& path, const std::string& out)
{
    auto checkpoint = loadCheckpoint (path);
    const auto before = checkpoint.blobs.size();
    checkpoint.blobs.clear();
    saveCheckpoint (out, checkpoint);
    std::printf ("wrote %s: %s without its %zu training blob(s) (sha256 %s)\n", out.c_str(), path.c_str(), before, checkpoint.contentHash.c_str());
}
} // namespace

void addStripCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("strip", "Write an inference-only copy of a checkpoint (without optimizer and training state)");
    auto path = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    command->add_option ("checkpoint", *path, "An Ictus checkpoint")->required()->check (CLI::ExistingFile);
    command->add_option ("--out", *out, "The copy to write")->required();
    command->callback ([=] { stripCheckpoint (*path, *out); });
}

void addInfoCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("info", "Print a checkpoint's kind, config and metadata");
    auto path = std::make_shared<std::string>();
    auto json = std::make_shared<bool> (false);
    command->add_option ("checkpoint", *path, "An Ictus checkpoint (.ictus)")->required()->check (CLI::ExistingFile);
    command->add_flag ("--json", *json, "One line of JSON instead of indented JSON");
    command->callback ([=] { printInfo (*path, *json); });
}

} // namespace ictus::cli
