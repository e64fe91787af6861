#pragma once

// What a training run saves beside its model so that --resume continues bit-for-bit: optimizer state, the RNG
// state, the step, the loader position and (with EMA) the raw weights. Shared by both training commands.

#include "data/BatchLoader.h"
#include "models/Checkpoint.h"

#include <torch/torch.h>

#include <string>

namespace ictus::cli
{

/** The resumable state of a run, stored in a checkpoint as blobs. */
struct TrainingState
{
    int64_t step = 0;
    LoaderPosition loader;
    torch::Tensor rngState;  ///< torch::Generator::get_state()
    std::string optimizer;   ///< archiveToBlob of the optimizer
    NamedTensors rawWeights; ///< with EMA: the un-averaged trainable weights (else empty)
    nlohmann::json recipe;   ///< the options of the run (checked on resume)
};

/** Adds the state to a checkpoint (blobs "training", "optimizer", "rng", "raw-weights"). */
void storeTrainingState (Checkpoint& checkpoint, const TrainingState& state);

/** Reads the state back; throws ictus::Error naming the file when it is not a resumable checkpoint. */
TrainingState readTrainingState (const Checkpoint& checkpoint);

/** The optimizer's state as a blob. */
std::string optimizerBlob (torch::optim::Optimizer& optimizer);

/** Restores the optimizer's state from a blob. */
void restoreOptimizer (torch::optim::Optimizer& optimizer, const std::string& blob);

/** An exponential moving average of a module's parameters. */
class WeightAverage
{
public:
    /** Tracks the parameters with decay (0 = off). */
    WeightAverage (const std::vector<torch::Tensor>& parameters, double decay);

    /** Updates the average after an optimizer step. */
    void update();

    /** Whether averaging is on. */
    bool enabled() const { return decay > 0; }

    /** Swaps the averaged values into the parameters (and back on the second call). */
    void swap();

    /** The averaged values. */
    const std::vector<torch::Tensor>& values() const { return averaged; }

    /** Replaces the averaged values (resume). */
    void setValues (const std::vector<torch::Tensor>& values);

private:
    std::vector<torch::Tensor> parameters, averaged;
    double decay;
};

} // namespace ictus::cli
