#pragma once

#include "models/StateDict.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ictus
{

/** Ictus's own checkpoint: one file with a kind, the model config, metadata, named tensors and named binary blobs.

    File layout (all integers little-endian):
      bytes 0-7    magic "ICTUSCKP"
      bytes 8-11   uint32 format version (Checkpoint::formatVersion)
      bytes 12-19  uint64 header length H
      next H bytes header, UTF-8 JSON: { "format_version", "kind", "config", "metadata",
                   "tensors": [ { "name", "dtype", "shape", "offset", "bytes" } ], "blobs": [ { "name", "offset",
   "bytes" } ], "data_bytes", "sha256" } then         the data section: raw little-endian tensor data (C order) and
   blobs at their offsets (64-byte aligned). "sha256" is the SHA-256 (OpenSSL) of the header JSON without the "sha256"
   field, as nlohmann::json::dump() writes it, followed by the data section; loading recomputes it. Writes go through
   core/AtomicFile.h (temp file + rename). */
struct Checkpoint
{
    static constexpr uint32_t formatVersion = 1; ///< the newest version this build reads and the one it writes

    std::string kind;                                       ///< "m2snet", "m2sgan", "diffusion-conductor", ...
    nlohmann::json config = nlohmann::json::object();       ///< the model's configuration
    nlohmann::json metadata = nlohmann::json::object();     ///< mel parameters, fps, keypoint layout, recipe, step, ...
    NamedTensors tensors;                                   ///< weights and buffers (CPU; any dtype below)
    std::vector<std::pair<std::string, std::string>> blobs; ///< opaque bytes: optimizer state, RNG states, ...
    std::string contentHash; ///< filled by load and save: the header and data SHA-256, hex
    std::string path;        ///< filled by load: the file it came from

    /** The tensor with this name; throws ictus::Error when absent. */
    const torch::Tensor& tensor (const std::string& name) const;

    /** The tensors whose names start with prefix, with the prefix removed. */
    NamedTensors tensorsUnder (const std::string& prefix) const;

    /** Whether a blob with this name exists. */
    bool hasBlob (const std::string& name) const;

    /** The blob with this name; throws ictus::Error when absent. */
    const std::string& blob (const std::string& name) const;

    /** Sets (or replaces) a blob. */
    void setBlob (const std::string& name, std::string bytes);
};

/** A checkpoint of a module: its state dict, a kind, a config, and standardMetadata() merged with extra metadata. */
Checkpoint makeCheckpoint (const std::string& kind, const torch::nn::Module& module,
                           nlohmann::json config = nlohmann::json::object(),
                           const nlohmann::json& extraMetadata = nlohmann::json::object());

/** The metadata every Ictus checkpoint carries: mel parameters (§2), frame rates, keypoint layout (§1). */
nlohmann::json standardMetadata();

/** Writes a checkpoint atomically; sets checkpoint.contentHash. Throws ictus::Error on a non-CPU/unsupported tensor. */
void saveCheckpoint (const std::string& path, Checkpoint& checkpoint);

/** Reads and validates a checkpoint: magic, format version (newer: error), sizes (truncation), tensor index,
    content hash, and (when expectedKind is not empty) the kind. Every failure is an ictus::Error naming the file. */
Checkpoint loadCheckpoint (const std::string& path, const std::string& expectedKind = {});

/** A checkpoint file's bytes, read whole; ictus::Error when it cannot be opened. */
std::string readCheckpointFile (const std::string& path);

/** loadCheckpoint of a file already read (`path` names it in messages): for a caller that also needs its bytes. */
Checkpoint checkpointFromBytes (const std::string& file, const std::string& path, const std::string& expectedKind = {});

/** Copies the checkpoint's tensors under prefix into a module, strictly (shape or key mismatch: ictus::Error). */
void loadModule (torch::nn::Module& module, const Checkpoint& checkpoint, const std::string& prefix = {});

/** A serialised torch::serialize::OutputArchive (e.g. optimizer state) as a blob, and back into an InputArchive. */
std::string archiveToBlob (torch::serialize::OutputArchive& archive);

/** Loads a blob made by archiveToBlob into an InputArchive. */
void blobToArchive (const std::string& blob, torch::serialize::InputArchive& archive);

} // namespace ictus
