#pragma once

#include "models/M2SGan.h"
#include "models/M2SNet.h"
#include "models/StateDict.h"
#include "models/TorchArchive.h"

#include <string>

namespace ictus
{

/** Which of the authors' models a PyTorch file holds. */
enum class ReferenceKind
{
    m2snet,
    m2sgan,
    diffusionConductor,
    unknown
};

/** Names a kind as our checkpoint format does: "m2snet", "m2sgan", "diffusion-conductor", "unknown". */
std::string kindName (ReferenceKind kind);

/** Recognises the authors' file from its keys (fuse_layer: M2SNet; noise_BN: M2S-GAN; encoder.*: DC trainer). */
ReferenceKind detectReferenceKind (const TorchArchive& archive);

/** The authors' state dict made ready for our modules (spec §9.4): a leading `module.` (DataParallel) removed,
    weight_g / weight_v folded into weight = g v / ||v|| (norm per output channel), `network.N.net.*` aliases
    dropped. */
NamedTensors normaliseReferenceKeys (const NamedTensors& tensors);

/** Loads VirtualConductor's M2SNet_official_pretrained.pt or M2SNet_test_official_pretrained.pt (or a DC
    M2SNet_*.pt with `module.` keys) into an M2SNet in eval mode. Unknown or missing keys: ictus::Error listing them. */
M2SNet importM2SNet (const std::string& path);

/** Loads VirtualConductor's M2SGAN_official_pretrained.pt into a generator in eval mode (weight norm folded). */
M2SGanGenerator importM2SGan (const std::string& path);

/** Converts an authors' M2SNet or M2S-GAN file to our checkpoint format (models/Checkpoint.h), atomically.
    Returns the kind written. A Diffusion-Conductor .tar is refused here (engine/diffusion converts those). */
ReferenceKind convertReferenceCheckpoint (const std::string& inputPath, const std::string& outputPath);

} // namespace ictus
