// Batch-loader throughput: batch 32 x 30 s windows (mel 2700 x 128, motion 900 x 13 x 2, ~47 MB a batch) from a
// generated ~1 GB folder set in ConductorMotion100 layout (340 clips of 60 s), 2 workers.
// ICTUS_BENCH_DATA_CLIPS overrides the clip count. The folder is made in /tmp at start and deleted at exit.

#include "core/Npy.h"
#include "data/BatchLoader.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <iostream>
#include <sys/resource.h>
#include <unistd.h>

using namespace ictus;
namespace fs = std::filesystem;

namespace
{
std::string benchRoot;
std::shared_ptr<const ConductorDataset> dataset, mappedDataset;

int clipCount()
{
    const char* env = std::getenv ("ICTUS_BENCH_DATA_CLIPS");
    return env ? std::max (1, std::atoi (env)) : 340;
}

void makeFolders()
{
    benchRoot = (fs::temp_directory_path() / ("ictus-bench-data-" + std::to_string (::getpid()))).string();
    const int clips = clipCount();
    std::vector<float> mel (5400 * 128), motion (1800 * 26);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < clips; ++k)
    {
        for (std::size_t i = 0; i < mel.size(); ++i)
            mel[i] = float ((i * 2654435761u + std::size_t (k)) % 1000) / 1000.0f;
        for (std::size_t i = 0; i < motion.size(); ++i)
            motion[i] = 0.5f + float ((i + std::size_t (k)) % 97) / 970.0f;
        const auto folder = benchRoot + "/train/" + std::to_string (k);
        fs::create_directories (folder);
        writeNpy (folder + "/mel.npy", mel.data(), { 5400, 128 });
        writeNpy (folder + "/motion.npy", motion.data(), { 1800, 13, 2 });
    }
    const double s = std::chrono::duration<double> (std::chrono::steady_clock::now() - t0).count();
    const double gb = double (clips) * (mel.size() + motion.size()) * 4 / 1e9;
    std::cout << "generated " << clips << " clips of 60 s (" << gb << " GB) in " << benchRoot << " in " << s << " s\n";
    const auto o0 = std::chrono::steady_clock::now();
    dataset = std::make_shared<const ConductorDataset> (benchRoot, "train", BadFolderPolicy::fail);
    std::cout << "opened the dataset (header checks of " << dataset->size() << " folders) in "
              << std::chrono::duration<double> (std::chrono::steady_clock::now() - o0).count() << " s\n";
    auto mapped = std::make_shared<ConductorDataset> (benchRoot, "train", BadFolderPolicy::fail);
    mapped->setWindowReads (WindowReads::memoryMap);
    mappedDataset = mapped;
}

void removeFolders()
{
    dataset.reset();
    mappedDataset.reset();
    std::error_code ec;
    if (! benchRoot.empty())
        fs::remove_all (benchRoot, ec);
}

/** Drops the generated files from the page cache (only ours: posix_fadvise per file). */
void evictFromPageCache()
{
    for (const auto& c : dataset->clipList())
        for (const auto& path : { c.melPath, c.motionPath })
        {
            const int fd = ::open (path.c_str(), O_RDONLY);
            if (fd >= 0)
            {
                ::fdatasync (fd);
                ::posix_fadvise (fd, 0, 0, POSIX_FADV_DONTNEED);
                ::close (fd);
            }
        }
}

LoaderOptions benchOptions (int workers, bool readMel = true)
{
    LoaderOptions o;
    o.readMel = readMel;
    o.sampling = { 30.0, SamplingScheme::randomStart, true, 1 };
    o.batchSize = 32;
    o.workers = workers;
    o.prefetch = 4;
    return o;
}

void busyFor (double seconds)
{
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double> (seconds);
    volatile double x = 1.0;
    while (std::chrono::steady_clock::now() < end)
        for (int i = 0; i < 1000; ++i)
            x = x * 1.0000001 + 1e-9;
}

/** CPU seconds used by the whole process (all threads) so far. */
double processCpuSeconds()
{
    rusage r {};
    ::getrusage (RUSAGE_SELF, &r);
    return double (r.ru_utime.tv_sec + r.ru_stime.tv_sec) + 1e-6 * double (r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}

/** CPU seconds used by the calling thread. */
double threadCpuSeconds()
{
    timespec t {};
    ::clock_gettime (CLOCK_THREAD_CPUTIME_ID, &t);
    return double (t.tv_sec) + 1e-9 * double (t.tv_nsec);
}

double cpuAtStart = 0.0, consumerCpuAtStart = 0.0;

void startCpu()
{
    cpuAtStart = processCpuSeconds();
    consumerCpuAtStart = threadCpuSeconds();
}

/** Loader CPU per batch (all threads but the consumer's), which does not depend on how loaded the machine is. */
void reportCpu (benchmark::State& state)
{
    const double cpu = processCpuSeconds() - cpuAtStart - (threadCpuSeconds() - consumerCpuAtStart);
    state.counters["loader_cpu_ms_per_batch"] = 1e3 * cpu / double (std::max<int64_t> (state.iterations(), 1));
}

void report (benchmark::State& state, BatchLoader& loader)
{
    const auto stats = loader.waitStats();
    state.counters["batches_per_s"] = benchmark::Counter (double (state.iterations()), benchmark::Counter::kIsRate);
    state.counters["MB_per_s"] = benchmark::Counter (
        double (state.iterations()) * 32 * (2700 * 128 + 900 * 26) * 4 / 1e6, benchmark::Counter::kIsRate);
    state.counters["data_wait_fraction"] = stats.waitFraction();
    state.counters["wait_ms_per_batch"] = stats.batches ? 1e3 * stats.waitSeconds / double (stats.batches) : 0.0;
}

/** Pure loader throughput (page cache warm): the consumer only takes batches. */
void BM_LoaderThroughput (benchmark::State& state)
{
    BatchLoader loader (dataset, benchOptions (int (state.range (0))));
    loader.next(); // workers started and the queue filling
    loader.resetWaitStats();
    startCpu();
    for (auto _ : state)
        benchmark::DoNotOptimize (loader.next().mel.data_ptr());
    reportCpu (state);
    report (state, loader);
}

/** The same through core/Npy.h memory maps instead of one pread per window. */
void BM_LoaderThroughputMemoryMap (benchmark::State& state)
{
    BatchLoader loader (mappedDataset, benchOptions (int (state.range (0))));
    loader.next();
    loader.resetWaitStats();
    startCpu();
    for (auto _ : state)
        benchmark::DoNotOptimize (loader.next().mel.data_ptr());
    reportCpu (state);
    report (state, loader);
}

/** Throughput with the files evicted from the page cache first (read from disk). */
void BM_LoaderColdCache (benchmark::State& state)
{
    evictFromPageCache();
    BatchLoader loader (dataset, benchOptions (int (state.range (0))));
    loader.resetWaitStats();
    for (auto _ : state)
        benchmark::DoNotOptimize (loader.next().mel.data_ptr());
    report (state, loader);
}

/** A consumer that computes for range(1) ms per step on one core: the loader's measured data-wait fraction;
    range(2) = 0: motion only (the diffusion trainer with its music features cached). */
void BM_LoaderWithTrainingStep (benchmark::State& state)
{
    BatchLoader loader (dataset, benchOptions (int (state.range (0)), state.range (2) != 0));
    const double step = double (state.range (1)) / 1000.0;
    loader.next();
    busyFor (0.5); // let the workers fill the prefetch queue, as during a real run
    loader.resetWaitStats();
    startCpu();
    for (auto _ : state)
    {
        auto b = loader.next();
        busyFor (step);
        benchmark::DoNotOptimize (b.motion.data_ptr());
    }
    reportCpu (state);
    report (state, loader);
}
} // namespace

BENCHMARK (BM_LoaderThroughput)->Arg (2)->Arg (1)->Unit (benchmark::kMillisecond)->UseRealTime()->MinTime (3.0);
BENCHMARK (BM_LoaderThroughputMemoryMap)->Arg (2)->Unit (benchmark::kMillisecond)->UseRealTime()->MinTime (3.0);
BENCHMARK (BM_LoaderWithTrainingStep)
    ->Args ({ 2, 100, 1 })
    ->Args ({ 2, 300, 1 })
    ->Args ({ 2, 1000, 1 })
    ->Args ({ 2, 100, 0 })
    ->Args ({ 2, 300, 0 })
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations (12);
// Last: it leaves the files out of the page cache.
BENCHMARK (BM_LoaderColdCache)->Arg (2)->Unit (benchmark::kMillisecond)->UseRealTime()->Iterations (20);

int main (int argc, char** argv)
{
    benchmark::Initialize (&argc, argv);
    makeFolders();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    removeFolders();
    return 0;
}
