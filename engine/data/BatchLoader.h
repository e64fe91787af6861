#pragma once

#include "data/Dataset.h"
#include "data/WindowSampler.h"

#include <torch/types.h>

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ictus
{

class TensorPool;

/** How the loader batches the sampler's windows. */
struct LoaderOptions
{
    SamplerOptions sampling; ///< window length, scheme, shuffle, seed
    int batchSize = 32;
    bool dropLast = true; ///< leave out an epoch's incomplete last batch (as both references do)
    int workers = 2;      ///< prefetching threads (at least 1)
    int prefetch = 4;     ///< batches built ahead of the consumer (at least 1)
    bool readMel =
        true; ///< false: batches carry motion only (the consumer has the music features cached), 1/15 of the bytes
    int shards = 1; ///< data parallelism: the processes sharing each batch (a global batch is batchSize x shards)
    int shard = 0;  ///< which of them this loader feeds: rows [shard x batchSize, (shard + 1) x batchSize) of each
};

/** One batch of aligned windows, float32 on the CPU. */
struct Batch
{
    torch::Tensor mel;              ///< (B, 3 T, 128); undefined when the loader reads no mel
    torch::Tensor motion;           ///< (B, T, 13, 2)
    std::vector<WindowRef> windows; ///< where each row came from
    std::vector<uint64_t> keys; ///< each row's random key, a function of (seed, epoch, item): not of the batch or shard
    int64_t epoch = 0;
    int64_t index = 0; ///< batch number within the epoch
};

/** Where a loader stands: enough to continue bit-for-bit (the sampler is counter-based: no other RNG state exists). */
struct LoaderPosition
{
    uint64_t seed = 0;
    int64_t epoch = 0;
    int64_t batch = 0;        ///< the next batch to be returned, within the epoch
    uint64_t fingerprint = 0; ///< the dataset and settings it belongs to

    /** One line of text, e.g. "ictus-loader-v1 seed=7 epoch=2 batch=15 fingerprint=123". */
    std::string toString() const;

    /** Parses toString()'s line; throws ictus::Error on anything else. */
    static LoaderPosition fromString (const std::string& text);

    bool operator== (const LoaderPosition& o) const
    {
        return seed == o.seed && epoch == o.epoch && batch == o.batch && fingerprint == o.fingerprint;
    }
};

/** Time the consumer spent blocked in next(), for the trainer's data-wait fraction. */
struct DataWaitStats
{
    int64_t batches = 0;         ///< batches returned since the last reset
    double waitSeconds = 0.0;    ///< time spent inside next() waiting for a batch
    double elapsedSeconds = 0.0; ///< time since the last reset (or the first next())

    /** waitSeconds / elapsedSeconds (0 when nothing elapsed). */
    double waitFraction() const { return elapsedSeconds > 0.0 ? waitSeconds / elapsedSeconds : 0.0; }
};

/**
 * A seeded, shuffled, multi-threaded batch loader over a ConductorDataset. Worker threads build batches ahead;
 * batch g's content depends only on (seed, epoch, index), never on thread timing. The loader runs over epochs
 * without end (Batch::epoch says where it is); position() / seek() save and restore it exactly.
 */
class BatchLoader
{
public:
    /** Starts the workers. Throws ictus::Error when an epoch would hold no batch. */
    BatchLoader (std::shared_ptr<const ConductorDataset> dataset, LoaderOptions options);

    /** Stops and joins the workers. */
    ~BatchLoader();

    BatchLoader (const BatchLoader&) = delete;
    BatchLoader& operator= (const BatchLoader&) = delete;

    /** The next batch (blocks until it is ready); rethrows a worker's ictus::Error for that batch. */
    Batch next();

    /** Batches in one epoch (drop_last decides about the incomplete one). */
    int64_t batchesPerEpoch() const { return perEpoch; }

    /** The position of the batch next() will return. */
    LoaderPosition position() const;

    /** Continues from a saved position; throws ictus::Error when it belongs to other data or settings. */
    void seek (const LoaderPosition& position);

    /** The consumer's wait statistics since the last reset. */
    DataWaitStats waitStats() const;

    /** Starts a new statistics window now. */
    void resetWaitStats();

    /** The window sampler (window length, items per epoch). */
    const WindowSampler& sampler() const { return windows; }

    /** The options in use. */
    const LoaderOptions& options() const { return opts; }

    /** The dataset and settings fingerprint stored in positions. */
    uint64_t fingerprint() const { return print; }

    /** The fingerprint the same data and settings would have with another global batch size (batchSize x shards). */
    uint64_t fingerprintFor (int64_t globalBatch) const;

    /** The position of the batch holding the epoch's item `item` (its earlier items are read again; past the last
     * batch: the next epoch). */
    LoaderPosition positionOfItem (int64_t epoch, int64_t item) const;

private:
    void startWorkers();
    void stopWorkers();
    void workerLoop();
    Batch build (int64_t globalBatch) const;

    std::shared_ptr<const ConductorDataset> data;
    std::shared_ptr<TensorPool> pool; ///< recycled batch buffers (no fresh, zero-filled pages per batch)
    LoaderOptions opts;
    WindowSampler windows;
    int64_t perEpoch = 0;
    uint64_t print = 0;

    mutable std::mutex lock;
    std::condition_variable readyCv, spaceCv;
    std::vector<std::thread> threads;
    std::map<int64_t, Batch> ready;
    std::map<int64_t, std::exception_ptr> failed;
    int64_t nextClaim = 0, nextConsume = 0;
    bool stopping = false;

    double waited = 0.0;
    int64_t returned = 0;
    double statsStart = -1.0;
};

/** Reads the given windows (all of one length in motion frames) into one batch; for evaluation lists. */
Batch loadWindows (const ConductorDataset& dataset, const std::vector<WindowRef>& windows, int frames);

} // namespace ictus
