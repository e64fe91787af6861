#pragma once

// The engine side of the Conductor facade (includes libtorch): for engine code and tests, never for the plugin.

#include "ictus/Conductor.h"
#include "diffusion/DiffusionModel.h"

#include <mutex>

namespace ictus
{

/** What a Conductor holds: the model, its identity and the lock that serializes calls. */
struct Conductor::Impl
{
    DiffusionModel model { nullptr };
    std::string id, hash;
    std::mutex mutex;
    MusicFeaturizer featurizer; ///< the model's music encoder unless a test substitutes a cheaper one
};

/** A Conductor around an in-memory model (tests, the trainer's previews). */
std::unique_ptr<Conductor> makeConductor (DiffusionModel model, const std::string& id, const std::string& hash,
                                          MusicFeaturizer featurizer = {});

/** Converts motion (N, 26) to and from the torch-free Motion, checking sizes and values. */
Motion toMotion (const torch::Tensor& xy);
torch::Tensor fromMotion (const Motion& motion);

/** Throws ictus::Error for an empty, mis-sized, too short or non-finite mel. */
void checkMel (const MelFrames& mel);

/** Converts a torch-free mel to (frames, 128) after checkMel. */
torch::Tensor fromMel (const MelFrames& mel);

} // namespace ictus
