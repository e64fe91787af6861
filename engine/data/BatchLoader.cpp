#include "data/BatchLoader.h"
#include "ictus/Error.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <sstream>

namespace ictus
{

namespace
{
double nowSeconds()
{
    return std::chrono::duration<double> (std::chrono::steady_clock::now().time_since_epoch()).count();
}

uint64_t settingsFingerprint (const ConductorDataset& d, const LoaderOptions& o, int frames, int64_t globalBatch)
{
    auto h = counterHash (d.fingerprint(), uint64_t (frames), uint64_t (o.sampling.scheme));
    return counterHash (h, uint64_t (globalBatch), (o.sampling.shuffle ? 2u : 0u) | (o.dropLast ? 1u : 0u));
}

int64_t globalBatchOf (const LoaderOptions& o)
{
    return int64_t (o.batchSize) * o.shards;
}

constexpr uint64_t sampleKeySalt = 0x6b65795f73616d70ull; // "key_samp": keys differ from the sampler's own draws

uint64_t parseField (const std::string& token, const std::string& key, const std::string& text)
{
    if (token.rfind (key + "=", 0) != 0 || token.size() == key.size() + 1)
        throw Error ("not a loader position: '" + text
                     + "' (expected ictus-loader-v1 seed=N epoch=N batch=N fingerprint=N)");
    try
    {
        std::size_t used = 0;
        const auto v = std::stoull (token.substr (key.size() + 1), &used);
        if (used == token.size() - key.size() - 1)
            return v;
    }
    catch (const std::exception&)
    {
    }
    throw Error ("not a loader position: bad number in '" + token + "'");
}
} // namespace

std::string LoaderPosition::toString() const
{
    return "ictus-loader-v1 seed=" + std::to_string (seed) + " epoch=" + std::to_string (epoch)
           + " batch=" + std::to_string (batch) + " fingerprint=" + std::to_string (fingerprint);
}

LoaderPosition LoaderPosition::fromString (const std::string& text)
{
    std::istringstream in (text);
    std::string magic, s, e, b, f, extra;
    in >> magic >> s >> e >> b >> f;
    if (magic != "ictus-loader-v1" || (in >> extra))
        throw Error ("not a loader position: '" + text
                     + "' (expected ictus-loader-v1 seed=N epoch=N batch=N fingerprint=N)");
    LoaderPosition p;
    p.seed = parseField (s, "seed", text);
    p.epoch = int64_t (parseField (e, "epoch", text));
    p.batch = int64_t (parseField (b, "batch", text));
    p.fingerprint = parseField (f, "fingerprint", text);
    return p;
}

/** Float32 CPU tensors whose buffers go back to the pool when the last tensor using them is freed. */
class TensorPool : public std::enable_shared_from_this<TensorPool>
{
public:
    explicit TensorPool (std::size_t keep) : maxKept (keep) {}

    ~TensorPool()
    {
        for (auto& [bytes, p] : spare)
            std::free (p);
    }

    torch::Tensor take (const std::vector<int64_t>& sizes)
    {
        std::size_t count = 1;
        for (auto s : sizes)
            count *= std::size_t (s);
        const std::size_t bytes = std::max<std::size_t> (count * sizeof (float), 64);
        void* p = reuse (bytes);
        if (p == nullptr && ::posix_memalign (&p, 64, bytes) != 0)
            throw Error ("out of memory for a batch of " + std::to_string (bytes) + " bytes");
        auto self = shared_from_this();
        return torch::from_blob (
            p, sizes, [self, bytes] (void* q) { self->give (q, bytes); }, torch::kFloat32);
    }

private:
    void* reuse (std::size_t bytes)
    {
        std::lock_guard<std::mutex> guard (lock);
        for (auto it = spare.begin(); it != spare.end(); ++it)
            if (it->first == bytes)
            {
                void* p = it->second;
                spare.erase (it);
                return p;
            }
        return nullptr;
    }

    void give (void* p, std::size_t bytes)
    {
        std::lock_guard<std::mutex> guard (lock);
        if (spare.size() < maxKept)
            spare.emplace_back (bytes, p);
        else
            std::free (p);
    }

    std::mutex lock;
    std::size_t maxKept;
    std::vector<std::pair<std::size_t, void*>> spare;
};

namespace
{
void fillWindows (const ConductorDataset& dataset, const std::vector<WindowRef>& windows, int frames, Batch& batch)
{
    const auto b = int64_t (windows.size());
    const auto melStride = int64_t (frames) * layout::melPerMotion * layout::melBins;
    const auto motionStride = int64_t (frames) * layout::joints * layout::coords;
    for (int64_t i = 0; i < b; ++i)
    {
        const auto& w = windows[std::size_t (i)];
        dataset.readWindow (w.clip, w.start, frames,
                            batch.mel.defined() ? batch.mel.data_ptr<float>() + i * melStride : nullptr,
                            batch.motion.data_ptr<float>() + i * motionStride);
    }
    batch.windows = windows;
}
} // namespace

Batch loadWindows (const ConductorDataset& dataset, const std::vector<WindowRef>& windows, int frames)
{
    const auto b = int64_t (windows.size());
    Batch batch;
    batch.mel = torch::empty ({ b, int64_t (frames) * layout::melPerMotion, layout::melBins }, torch::kFloat32);
    batch.motion = torch::empty ({ b, frames, layout::joints, layout::coords }, torch::kFloat32);
    fillWindows (dataset, windows, frames, batch);
    return batch;
}

BatchLoader::BatchLoader (std::shared_ptr<const ConductorDataset> dataset, LoaderOptions options)
    : data (std::move (dataset)), opts (options), windows (*data, options.sampling)
{
    pool = std::make_shared<TensorPool> (
        std::size_t (2 * (std::max (options.prefetch, 1) + std::max (options.workers, 1) + 2)));
    check (opts.batchSize > 0, "batch size must be positive, got " + std::to_string (opts.batchSize));
    check (opts.workers > 0 && opts.prefetch > 0, "the loader needs at least one worker and one prefetched batch");
    check (opts.shards > 0 && opts.shard >= 0 && opts.shard < opts.shards,
           "loader shard " + std::to_string (opts.shard) + " of " + std::to_string (opts.shards) + " does not exist");
    const auto items = windows.itemsPerEpoch(), global = globalBatchOf (opts);
    perEpoch = opts.dropLast ? items / global : (items + global - 1) / global;
    if (perEpoch == 0)
        throw Error (data->folder(), "an epoch holds no complete batch (drop_last)",
                     std::to_string (global) + " windows or more"
                         + (opts.shards > 1 ? " (the batch times the processes)" : ""),
                     std::to_string (items));
    print = settingsFingerprint (*data, opts, windows.windowFrames(), global);
    startWorkers();
}

BatchLoader::~BatchLoader()
{
    stopWorkers();
}

void BatchLoader::startWorkers()
{
    stopping = false;
    for (int i = 0; i < opts.workers; ++i)
        threads.emplace_back ([this] { workerLoop(); });
}

void BatchLoader::stopWorkers()
{
    {
        std::lock_guard<std::mutex> guard (lock);
        stopping = true;
    }
    spaceCv.notify_all();
    for (auto& t : threads)
        t.join();
    threads.clear();
}

Batch BatchLoader::build (int64_t globalBatch) const
{
    const auto epoch = globalBatch / perEpoch, index = globalBatch % perEpoch;
    const auto first = index * globalBatchOf (opts) + int64_t (opts.shard) * opts.batchSize;
    const auto count = std::clamp<int64_t> (windows.itemsPerEpoch() - first, 0, opts.batchSize);
    const int frames = windows.windowFrames();
    Batch batch;
    if (opts.readMel)
        batch.mel = pool->take ({ count, int64_t (frames) * layout::melPerMotion, layout::melBins });
    batch.motion = pool->take ({ count, frames, layout::joints, layout::coords });
    fillWindows (*data, windows.items (epoch, first, count), frames, batch);
    for (int64_t i = 0; i < count; ++i)
        batch.keys.push_back (counterHash (opts.sampling.seed ^ sampleKeySalt, uint64_t (epoch), uint64_t (first + i)));
    batch.epoch = epoch;
    batch.index = index;
    return batch;
}

void BatchLoader::workerLoop()
{
    for (;;)
    {
        int64_t g = 0;
        {
            std::unique_lock<std::mutex> guard (lock);
            spaceCv.wait (guard, [this] { return stopping || nextClaim < nextConsume + opts.prefetch; });
            if (stopping)
                return;
            g = nextClaim++;
        }
        Batch batch;
        std::exception_ptr error;
        try
        {
            batch = build (g);
        }
        catch (...)
        {
            error = std::current_exception();
        }
        {
            std::lock_guard<std::mutex> guard (lock);
            if (error)
                failed[g] = error;
            else
                ready[g] = std::move (batch);
        }
        readyCv.notify_all();
    }
}

Batch BatchLoader::next()
{
    const double start = nowSeconds();
    std::unique_lock<std::mutex> guard (lock);
    if (statsStart < 0.0)
        statsStart = start;
    const auto g = nextConsume;
    readyCv.wait (guard, [this, g] { return ready.count (g) > 0 || failed.count (g) > 0; });
    ++nextConsume;
    waited += nowSeconds() - start;
    ++returned;
    if (auto f = failed.find (g); f != failed.end())
    {
        auto error = f->second;
        failed.erase (f);
        guard.unlock();
        spaceCv.notify_all();
        std::rethrow_exception (error);
    }
    auto batch = std::move (ready[g]);
    ready.erase (g);
    guard.unlock();
    spaceCv.notify_all();
    return batch;
}

uint64_t BatchLoader::fingerprintFor (int64_t globalBatch) const
{
    return settingsFingerprint (*data, opts, windows.windowFrames(), globalBatch);
}

LoaderPosition BatchLoader::positionOfItem (int64_t epoch, int64_t item) const
{
    const auto batch = item / globalBatchOf (opts);
    if (batch >= perEpoch)
        return { opts.sampling.seed, epoch + 1, 0, print };
    return { opts.sampling.seed, epoch, batch, print };
}

LoaderPosition BatchLoader::position() const
{
    std::lock_guard<std::mutex> guard (lock);
    return { opts.sampling.seed, nextConsume / perEpoch, nextConsume % perEpoch, print };
}

void BatchLoader::seek (const LoaderPosition& p)
{
    if (p.fingerprint != print || p.seed != opts.sampling.seed)
        throw Error ("cannot resume the data loader: the saved position belongs to other data or loader settings "
                     "(dataset, window, "
                     "scheme, shuffle, batch size, drop_last or seed changed)");
    check (p.epoch >= 0 && p.batch >= 0 && p.batch < perEpoch, "cannot resume the data loader: position out of range");
    stopWorkers();
    ready.clear();
    failed.clear();
    nextClaim = nextConsume = p.epoch * perEpoch + p.batch;
    startWorkers();
}

DataWaitStats BatchLoader::waitStats() const
{
    std::lock_guard<std::mutex> guard (lock);
    DataWaitStats s;
    s.batches = returned;
    s.waitSeconds = waited;
    s.elapsedSeconds = statsStart < 0.0 ? 0.0 : nowSeconds() - statsStart;
    return s;
}

void BatchLoader::resetWaitStats()
{
    std::lock_guard<std::mutex> guard (lock);
    waited = 0.0;
    returned = 0;
    statsStart = nowSeconds();
}

} // namespace ictus
