#pragma once

// SyncBatchNorm for the syncable layers of the engine's encoders (models/SyncableBatchNorm.h): in training mode
// each layer normalises with the mean and variance of the global batch, summed over the ranks by a differentiable
// all-reduce (its backward is the all-reduce of the gradients), so the contrastive stage of N processes of batch B
// computes what one process of batch N x B does.

#include "distributed/World.h"

namespace ictus::cli
{

/** Installs the job's statistics for every syncable BatchNorm while it lives (a world of one: nothing changes). */
class SyncBatchNormScope
{
public:
    /** Installs them when the world has several processes. */
    explicit SyncBatchNormScope (World& world);

    /** Puts back each batch's own statistics. */
    ~SyncBatchNormScope();

    SyncBatchNormScope (const SyncBatchNormScope&) = delete;
    SyncBatchNormScope& operator= (const SyncBatchNormScope&) = delete;

private:
    bool installed = false;
};

} // namespace ictus::cli
