// The c10d world and the gradient averaging, with two ranks as two threads of this process over loopback.
#include "ictus/Error.h"
#include "distributed/GradientSync.h"
#include "distributed/Launcher.h"
#include "distributed/World.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <functional>
#include <future>

using namespace ictus;
using namespace ictus::cli;

namespace
{
/** Runs body(world) on ranks 0 and 1 of a fresh job at once; rethrows the first rank's failure. */
void onTwoRanks (const std::function<void (World&)>& body, double timeoutSeconds = 30.0)
{
    const int port = freePort();
    auto rank = [&] (int r)
    {
        WorldOptions o;
        o.rank = r;
        o.size = 2;
        o.masterPort = port;
        o.timeoutSeconds = timeoutSeconds;
        World world (o);
        body (world);
    };
    auto one = std::async (std::launch::async, rank, 1);
    std::exception_ptr failure;
    try
    {
        rank (0);
    }
    catch (...)
    {
        failure = std::current_exception();
    }
    try
    {
        one.get();
    }
    catch (...)
    {
        if (! failure)
            failure = std::current_exception();
    }
    if (failure)
        std::rethrow_exception (failure);
}
} // namespace

TEST (World, GradientsAreAveragedAcrossRanksInSeveralBucketsAndAMissingOneCountsAsZero)
{
    onTwoRanks (
        [] (World& world)
        {
            const float r = float (world.rank());
            std::vector<torch::Tensor> params { torch::zeros ({ 3 }, torch::requires_grad()),
                                                torch::zeros ({ 2, 2 }, torch::requires_grad()),
                                                torch::zeros ({ 5 }, torch::requires_grad()),
                                                torch::zeros ({ 1 }, torch::requires_grad()) };
            params[0].mutable_grad() = torch::full ({ 3 }, 1.0f + r);     // 1 and 2: mean 1.5
            params[1].mutable_grad() = torch::full ({ 2, 2 }, 10.0f * r); // 0 and 10: mean 5
            if (world.rank() == 1)
                params[2].mutable_grad() = torch::full ({ 5 }, 4.0f); // rank 0 has none: mean 2
            GradientSync sync (world, params, 12);                    // 12 bytes: a bucket per tensor or so
            EXPECT_GE (sync.bucketCount(), 3);
            EXPECT_FALSE (sync.average (false));
            EXPECT_TRUE (torch::allclose (params[0].grad(), torch::full ({ 3 }, 1.5f)));
            EXPECT_TRUE (torch::allclose (params[1].grad(), torch::full ({ 2, 2 }, 5.0f)));
            ASSERT_TRUE (params[2].grad().defined());
            EXPECT_TRUE (torch::allclose (params[2].grad(), torch::full ({ 5 }, 2.0f)));
            EXPECT_FALSE (params[3].grad().defined())
                << "no rank had a gradient: none, as in one process (Adam skips it)";
            EXPECT_TRUE (sync.average (world.rank() == 1)) << "one rank's Ctrl-C stops both after the same step";
        });
}

TEST (World, BroadcastGivesEveryRankRankZerosTensorsAndText)
{
    onTwoRanks (
        [] (World& world)
        {
            std::vector<torch::Tensor> t { torch::full ({ 4 }, float (world.rank() + 7)),
                                           torch::full ({ 2, 3 }, double (world.rank()), torch::kFloat64) };
            world.broadcast (t, "test tensors");
            EXPECT_TRUE (torch::equal (t[0], torch::full ({ 4 }, 7.0f)));
            EXPECT_TRUE (torch::equal (t[1], torch::zeros ({ 2, 3 }, torch::kFloat64)));
            EXPECT_EQ (world.broadcastText (world.isMain() ? std::string ("from rank 0\n\0x", 14) : "other", "text"),
                       std::string ("from rank 0\n\0x", 14));
            EXPECT_EQ (world.broadcastText (world.isMain() ? "" : "ignored", "empty text"), "");
        });
}

TEST (World, ADifferenceBetweenRanksIsRefusedOnEveryRankWithTheField)
{
    std::atomic<int> refusals { 0 };
    onTwoRanks (
        [&] (World& world)
        {
            world.requireSame ("settings", "{\"lr\":0.1,\"batch\":4}");
            try
            {
                world.requireSame ("settings",
                                   world.isMain() ? "{\"lr\":0.1,\"batch\":4}" : "{\"lr\":0.1,\"batch\":8}");
            }
            catch (const Error& e)
            {
                ++refusals;
                EXPECT_NE (std::string (e.what()).find ("rank 1's settings differs from rank 0's"), std::string::npos)
                    << e.what();
                EXPECT_NE (std::string (e.what()).find ("batch: rank 0 4, rank 1 8"), std::string::npos) << e.what();
            }
            EXPECT_THROW (world.requireClose ("weights", world.rank() == 0 ? 1.0 : 1.001, 1e-6), Error);
            world.requireClose ("weights", 3.0, 0.0);
        });
    EXPECT_EQ (refusals.load(), 2);
}

TEST (World, TheOptionsComeFromTheFlagsOverTheEnvironment)
{
    ::setenv ("WORLD_SIZE", "4", 1);
    ::setenv ("RANK", "3", 1);
    ::setenv ("MASTER_PORT", "1234", 1);
    auto o = resolveWorld ({});
    EXPECT_EQ (o.size, 4);
    EXPECT_EQ (o.rank, 3);
    EXPECT_EQ (o.masterPort, 1234);
    WorldFlags flags;
    flags.rank = 1;
    flags.size = 2;
    flags.master = "10.0.0.1:29501";
    o = resolveWorld (flags);
    EXPECT_EQ (o.rank, 1);
    EXPECT_EQ (o.size, 2);
    EXPECT_EQ (o.masterAddress, "10.0.0.1");
    EXPECT_EQ (o.masterPort, 29501);
    ::setenv ("WORLD_SIZE", "two", 1);
    EXPECT_THROW (resolveWorld ({}), Error);
    for (const char* name : { "WORLD_SIZE", "RANK", "MASTER_PORT" })
        ::unsetenv (name);
    EXPECT_FALSE (resolveWorld ({}).distributed());
}
