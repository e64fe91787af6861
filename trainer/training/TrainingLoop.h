#pragma once

// The training loop every stage shares: data, Adam with gradient clipping, optional EMA, validation, JSON-lines
// log, progress, periodic atomic checkpoints, clean saves on Ctrl-C and bit-for-bit --resume; data-parallel over
// several processes (distributed/World) where the job says so, rank 0 logging and saving.

#include "data/BatchLoader.h"
#include "distributed/World.h"
#include "models/Checkpoint.h"

#include <CLI/CLI.hpp>
#include <torch/torch.h>

#include <map>
#include <string>

namespace ictus::cli
{

/** The options of a training run that do not depend on the stage. */
struct TrainingArgs
{
    std::string data, out, device = "cpu";
    bool resume = false;
    int batch = 32, workers = 2, threads = 0, valBatches = 4;
    double lr = 2e-4, lrFinal = 0.0, clip = 0.5, ema = 0.0, windowSeconds = 10.0;
    int64_t steps = 0, epochs = 0, checkpointEvery = 200, valEvery = 200, logEvery = 10;
    int64_t keepEvery = 0; ///< also keep a copy of the checkpoint at every multiple of this step (0: none)
    std::vector<int64_t> keepAt; ///< and at these steps (a stage's own, such as distillation's round ends)
    int64_t lrDecayFrom =
        -1; ///< the step after which the rate falls linearly to lrFinal at the last step (-1: constant)
    uint64_t seed = 0;
    SamplingScheme scheme = SamplingScheme::randomStart;
    bool shuffle = true;
    WorldFlags
        world; ///< data parallelism: --rank, --world-size, --master (else torchrun's variables; else one process)
    nlohmann::json recipe; ///< the stage's own options, stored in the checkpoint
    std::vector<std::string> fixedRecipe; ///< recipe keys a resume may not change (they shaped what was learnt)
};

/** What a stage supplies to the loop. */
class TrainingTask
{
public:
    virtual ~TrainingTask() = default;

    /** The parameters Adam optimizes. */
    virtual std::vector<torch::Tensor> trainableParameters() = 0;

    /** The whole model (saved and restored). */
    virtual torch::nn::Module& module() = 0;

    /** One forward pass (and backward when training); returns the logged terms, "loss" first. */
    virtual std::map<std::string, double> step (const Batch& batch, torch::Generator& gen, bool training) = 0;

    /** A checkpoint of the model with the given metadata. */
    virtual Checkpoint checkpoint (const nlohmann::json& metadata) = 0;

    /** Restores the model from a checkpoint written by checkpoint(). */
    virtual void load (const Checkpoint& checkpoint) = 0;

    /** The checkpoint kind this task writes. */
    virtual std::string kind() const = 0;

    /** Called once the splits are open, before the first step (val may be null): a task may precompute from them. */
    virtual void attachData (const ConductorDataset& /*train*/, const ConductorDataset* /*val*/) {}

    /** Whether the step needs the batches' mel (false where the task has the music features of that split cached). */
    virtual bool needsMel (bool /*validation*/) const { return true; }

    /** Called before each training step with the number of steps done (also the first after a resume). */
    virtual void beforeStep (int64_t /*stepsDone*/) {}
};

/** Where --keep-every keeps the checkpoint of a step: run.ictus -> run.step4000.ictus. */
std::string keptPath (const std::string& out, int64_t step);

/** Registers the shared options (--data, --out, --batch, --lr, --steps, --epochs, --window, --resume, ...). */
void addTrainingOptions (CLI::App& command, TrainingArgs& args);

/** Runs the training loop to the end, or until Ctrl-C, saving atomically. Throws ictus::Error on bad input. */
void runTraining (TrainingTask& task, TrainingArgs& args);

} // namespace ictus::cli
