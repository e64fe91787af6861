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
} // namespace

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
