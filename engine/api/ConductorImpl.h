#pragma once

// The engine side of the Conductor facade (includes libtorch): for engine code and tests, never for the plugin.

#include "ictus/Conductor.h"
#include "diffusion/DiffusionModel.h"

#include <mutex>

namespace ictus
{

/** What a Conductor holds: the model and its identity. */
struct Conductor::Impl
{
    DiffusionModel model { nullptr };
    std::string id, hash;
    MusicFeaturizer featurizer; ///< the model's music encoder unless a test substitutes a cheaper one
};

/** The lock every Conductor's model work in the process takes, one call at a time: libtorch's intra-op pool and
    OpenBLAS's pthreads server are the process's, and two callers at once (two plugin instances in one host, each
    with its worker) could hang OpenBLAS for good (plugin.vst3, session 33: a worker spinning in exec_blas while every
    later call waited on OpenBLAS's lock). A cancellable call that waits for it gives up when cancelled. */
std::timed_mutex& inferenceMutex();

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
