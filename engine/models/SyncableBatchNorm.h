#pragma once

// BatchNorm layers whose training-mode statistics a data-parallel trainer can take over every process's batch
// (PyTorch's SyncBatchNorm). Without a trainer's hook they compute what torch::nn::BatchNorm1d / 2d do, with the
// same parameters and buffers under the same names (checkpoints and the authors' state dicts load unchanged).
// libtorch does not export BatchNorm's base class, so these are modules of their own rather than subclasses.

#include <torch/nn/cloneable.h>
#include <torch/nn/pimpl.h>

#include <functional>

namespace ictus
{

/** A layer's parameters and running buffers, as the statistics hook sees them. */
struct BatchNormLayer
{
    double eps, momentum;
    const torch::Tensor &weight, &bias;
    torch::Tensor &runningMean, &runningVar;
};

/** Normalises a training-mode input with the statistics of the whole job and updates the layer's running ones. */
using BatchNormStatistics = std::function<torch::Tensor (const torch::Tensor& input, const BatchNormLayer& layer)>;

/** Installs the trainer's statistics for every syncable layer in training mode (empty: each batch's own). */
void setBatchNormStatistics (BatchNormStatistics statistics);

/** BatchNorm over channel 1 of inputs of `dims` dimensions (torch's defaults: eps 1e-5, momentum 0.1, affine). */
class SyncableBatchNormImpl : public torch::nn::Cloneable<SyncableBatchNormImpl>
{
public:
    /** A layer of `features` channels for inputs of the given ranks (BatchNorm1d: 2 or 3; BatchNorm2d: 4). */
    SyncableBatchNormImpl (int64_t features, std::vector<int64_t> ranks);

    /** As torch's BatchNorm, or the installed statistics in training mode. */
    torch::Tensor forward (const torch::Tensor& input);

    /** Sets the parameters and buffers to their initial values. */
    void reset() override;

    /** Prints the layer as torch's BatchNorm does. */
    void pretty_print (std::ostream& stream) const override;

    torch::Tensor weight, bias, running_mean, running_var, num_batches_tracked;

private:
    int64_t channels;
    std::vector<int64_t> inputRanks;
};
TORCH_MODULE (SyncableBatchNorm);

/** A BatchNorm1d (inputs (N, C) or (N, C, L)) that may be synchronised. */
inline SyncableBatchNorm SyncableBatchNorm1d (int64_t features)
{
    return SyncableBatchNorm (features, std::vector<int64_t> { 2, 3 });
}

/** A BatchNorm2d (inputs (N, C, H, W)) that may be synchronised. */
inline SyncableBatchNorm SyncableBatchNorm2d (int64_t features)
{
    return SyncableBatchNorm (features, std::vector<int64_t> { 4 });
}

} // namespace ictus
