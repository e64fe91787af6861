#include "commands/Commands.h"
#include "training/TrainingState.h"
#include "ictus/Error.h"
#include "models/Checkpoint.h"

#include <algorithm>
#include <filesystem>
#include <cstdio>
#include <iostream>

namespace ictus::cli
{

namespace
{
void printInfo (const std::string& path, bool json)
{
    const auto checkpoint = loadCheckpoint (path);
    nlohmann::json out = { { "path", path },
                           { "kind", checkpoint.kind },
                           { "sha256", checkpoint.contentHash },
                           { "config", checkpoint.config },
                           { "metadata", checkpoint.metadata } };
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

/** Puts a run's raw (not averaged) weights, kept for --resume, in place of the averaged ones. */
void useRawWeights (Checkpoint& checkpoint)
{
    if (! checkpoint.hasBlob ("raw-weights"))
        throw Error (checkpoint.path, "no raw weights to take", "a checkpoint written during a run with --ema",
                     checkpoint.blobs.empty() ? "an inference-only checkpoint (no training state)"
                                              : "no raw-weights blob");
    const auto raw = readTrainingState (checkpoint).rawWeights;
    if (raw.empty())
        throw Error (checkpoint.path, "no raw weights to take", "a checkpoint of a run with --ema",
                     "no raw-weights blob");
    for (const auto& entry : raw) // not a structured binding: C++17 lambdas cannot capture one (clang refuses)
    {
        const auto& name = entry.first;
        auto it = std::find_if (checkpoint.tensors.begin(), checkpoint.tensors.end(),
                                [&] (const auto& t) { return t.first == name; });
        if (it == checkpoint.tensors.end())
            throw Error (checkpoint.path, "raw weight '" + name + "' has no tensor of that name");
        it->second = entry.second;
    }
    checkpoint.metadata["weights"] = "raw (not averaged)";
}

void stripCheckpoint (const std::string& path, const std::string& out, bool raw)
{
    auto checkpoint = loadCheckpoint (path);
    if (raw)
        useRawWeights (checkpoint);
    const auto before = checkpoint.blobs.size();
    checkpoint.blobs.clear();
    if (const auto folder = std::filesystem::path (out).parent_path(); ! folder.empty())
        std::filesystem::create_directories (folder); // as generate and render make their --out
    saveCheckpoint (out, checkpoint);
    std::printf ("wrote %s: %s without its %zu training blob(s) (sha256 %s)\n", out.c_str(), path.c_str(), before,
                 checkpoint.contentHash.c_str());
}
} // namespace

void addStripCommand (CLI::App& app)
{
    auto* command = app.add_subcommand (
        "strip", "Write an inference-only copy of a checkpoint (without optimizer and training state)");
    auto path = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto raw = std::make_shared<bool> (false);
    command->add_option ("checkpoint", *path, "An Ictus checkpoint")->required()->check (CLI::ExistingFile);
    command->add_option ("--out", *out, "The copy to write")->required();
    command->add_flag ("--raw-weights", *raw,
                       "Keep the run's raw weights instead of their moving average (runs with --ema)");
    command->callback ([=] { stripCheckpoint (*path, *out, *raw); });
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
