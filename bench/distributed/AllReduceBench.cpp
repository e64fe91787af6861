// GradientSync::average on 2 ranks over loopback: the bucket copies and the Gloo all-reduce of one step.
#include "distributed/GradientSync.h"
#include "distributed/Launcher.h"
#include "distributed/World.h"

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <future>

using namespace ictus::cli;

namespace
{
std::vector<torch::Tensor> gradientsOf (int64_t parameters)
{
    std::vector<torch::Tensor> params;
    for (int64_t left = parameters; left > 0;
         left -= 65536) // tensors of 64 K values, as a transformer's are (more or less)
    {
        params.push_back (torch::zeros ({ std::min<int64_t> (left, 65536) }, torch::requires_grad()));
        params.back().mutable_grad() = torch::randn ({ params.back().numel() });
    }
    return params;
}

void averageOnTwoRanks (benchmark::State& state)
{
    const int64_t parameters = state.range (0);
    const int port = freePort();
    auto world = [port] (int rank)
    {
        WorldOptions o;
        o.rank = rank;
        o.size = 2;
        o.masterPort = port;
        return std::make_unique<World> (o);
    };
    auto peerWorld = std::async (std::launch::async, world, 1);
    auto mine = world (0);
    auto peer = peerWorld.get();
    auto myGrads = gradientsOf (parameters), peerGrads = gradientsOf (parameters);
    GradientSync mySync (*mine, myGrads), peerSync (*peer, peerGrads);
    for (auto _ : state)
    {
        auto other = std::async (std::launch::async, [&] { return peerSync.average (false); });
        benchmark::DoNotOptimize (mySync.average (false));
        other.get();
    }
    state.counters["MB"] = double (parameters) * 4.0 / 1e6;
    state.counters["buckets"] = mySync.bucketCount();
    state.SetBytesProcessed (int64_t (state.iterations()) * parameters * 4);
}
} // namespace

BENCHMARK (averageOnTwoRanks)
    ->Arg (1000000)
    ->Arg (5880000)
    ->Arg (20000000)
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
