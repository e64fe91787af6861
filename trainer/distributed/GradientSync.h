#pragma once

// Data parallelism's one exchange per step: every rank's gradients averaged, in buckets of flat buffers (as
// PyTorch's DDP: few large all-reduces instead of one per tensor), after the backward pass. The stop flag of
// Ctrl-C rides in the last bucket, so that every rank stops after the same step.

#include "distributed/World.h"

#include <torch/types.h>

#include <vector>

namespace ictus::cli
{

/** Averages the gradients of a fixed list of parameters across a World. */
class GradientSync
{
public:
    /** Plans buckets of about bucketBytes over the parameters (in reverse order: the last layers' gradients first). */
    GradientSync (World& world, std::vector<torch::Tensor> parameters, int64_t bucketBytes = int64_t (25) << 20);

    /** Replaces every gradient with the ranks' mean (a missing gradient counts as zero) and returns whether any
        rank asked to stop. A world of one process only returns stopRequested. */
    bool average (bool stopRequested);

    /** Seconds spent in the last average() (copying and communication). */
    double lastSeconds() const { return seconds; }

    /** The number of values averaged (the parameters' elements). */
    int64_t parameterCount() const;

    /** The number of all-reduces per step. */
    int bucketCount() const { return int (buckets.size()); }

private:
    struct Bucket
    {
        std::vector<int> members; ///< parameter indices
        torch::Tensor flat; ///< their gradients end to end (the last bucket also: a had-a-gradient flag per parameter,
                            ///< the stop flag)
    };

    void writeFlags (torch::Tensor flags, bool stopRequested) const;

    World& world;
    std::vector<torch::Tensor> params;
    std::vector<Bucket> buckets;
    double seconds = 0.0;
};

} // namespace ictus::cli
