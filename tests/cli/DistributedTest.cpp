// Data-parallel training end to end on loopback: `ictus launch` and processes started by hand with torchrun's
// variables, against one process with the same global batch.
#include "CliTestSupport.h"
#include "TestSupport.h"
#include "distributed/Launcher.h"
#include "models/Checkpoint.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace ictus;
using test::runIctus;
using test::runIctusWith;

namespace
{
const char* const tiny =
    " --layers 1 --positions 120 --window 2 --workers 1 --threads 1 --log-every 1 --val-every 2 --val-batches 1";

/** Float tolerance on weights after a few Adam steps: the ranks sum their halves of the batch in another order
    than one process (measured: below 1e-6). */
constexpr double weightTolerance = 1e-5;

/** A tiny dataset (4 clips of 6 s: 12 windows of 2 s per epoch) and its contrastive stage in dir; returns the options
    train-diffusion runs there share. */
std::string prepare (const std::string& dir)
{
    test::writeTinyDataset (dir + "/data", 4, 1, 0, 6);
    const auto contrastive =
        runIctus ("train-contrastive --data " + dir + "/data --out " + dir
                  + "/m2snet.ictus --steps 2 --batch 2 --window 6 --clip-seconds 2 --threads 1 --workers 1");
    EXPECT_EQ (contrastive.exitCode, 0) << contrastive.err;
    return " --data " + dir + "/data --music-encoder " + dir + "/m2snet.ictus --ema 0.9" + tiny + " --seed 3";
}

/** How far apart two checkpoints' floating-point tensors are (the same names in both), leaving out those whose name
    contains `skip` (when given): the largest absolute difference and the Euclidean distance. */
struct Apart
{
    double largest = 0.0, distance = 0.0;
};

Apart apart (const std::string& a, const std::string& b, const std::string& skip = {})
{
    const auto first = loadCheckpoint (a), second = loadCheckpoint (b);
    EXPECT_EQ (first.tensors.size(), second.tensors.size());
    Apart result;
    double squares = 0.0;
    for (const auto& [name, value] : first.tensors)
        if ((skip.empty() || name.find (skip) == std::string::npos) && value.is_floating_point())
        {
            const auto d = (value.to (torch::kFloat64) - second.tensor (name).to (torch::kFloat64)).abs();
            result.largest = std::max (result.largest, d.max().item<double>());
            squares += d.pow (2).sum().item<double>();
        }
    result.distance = std::sqrt (squares);
    return result;
}

double largestDifference (const std::string& a, const std::string& b)
{
    return apart (a, b).largest;
}

double distance (const std::string& a, const std::string& b, const std::string& skip)
{
    return apart (a, b, skip).distance;
}

std::string jobOf (int rank, int port)
{
    return "RANK=" + std::to_string (rank) + " WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string (port);
}

/** Starts `ictus <arguments>` as a rank (1 unless said) of a job of two in the background (output discarded),
    `wrapper` before it. */
void startRankOne (int port, const std::string& arguments, const std::string& wrapper = {}, int rank = 1)
{
    const auto command =
        "(" + jobOf (rank, port) + " " + wrapper + " " + ICTUS_EXECUTABLE + " " + arguments + " >/dev/null 2>&1 &)";
    ASSERT_EQ (std::system (command.c_str()), 0);
}

} // namespace

using test::expectCleanError;

TEST (Distributed, TwoProcessesOfBatchBEndWithTheWeightsOfOneProcessOfBatch2B)
{
    const auto dir = test::tempDir ("dist-diffusion");
    const auto common = prepare (dir);
    const auto one = runIctus ("train-diffusion" + common + " --batch 4 --steps 6 --out " + dir + "/one.ictus");
    ASSERT_EQ (one.exitCode, 0) << one.err;
    const auto two = runIctus ("launch --nproc 2 --master-port 0 -- train-diffusion" + common
                               + " --batch 2 --steps 6 --out " + dir + "/two.ictus");
    ASSERT_EQ (two.exitCode, 0) << two.err;
    EXPECT_NE (two.out.find ("2 processes"), std::string::npos) << two.out;
    const double difference = largestDifference (dir + "/one.ictus", dir + "/two.ictus");
    std::printf ("2 processes x batch 2 against 1 x 4 after 6 steps (EMA weights, raw weights, normalization): largest "
                 "difference %.3g\n",
                 difference);
    EXPECT_LE (difference, weightTolerance);
    EXPECT_TRUE (fs::exists (dir + "/two.ictus.log.jsonl"));

    // A different data order (another seed) moves the weights far more than that: the comparison can fail.
    auto reordered = common;
    reordered.replace (reordered.find ("--seed 3"), 8, "--seed 4");
    const auto other = runIctus ("train-diffusion" + reordered + " --batch 4 --steps 6 --out " + dir + "/other.ictus");
    ASSERT_EQ (other.exitCode, 0) << other.err;
    EXPECT_GT (largestDifference (dir + "/one.ictus", dir + "/other.ictus"), 100 * weightTolerance);
}

TEST (Distributed, AJobResumesWithAnotherNumberOfProcessesOrAnotherGlobalBatch)
{
    const auto dir = test::tempDir ("dist-resume");
    const auto common = prepare (dir);
    ASSERT_EQ (runIctus ("train-diffusion" + common + " --batch 4 --steps 6 --out " + dir + "/whole.ictus").exitCode,
               0);
    // 1 process to step 2, 2 processes to step 4, 1 process to step 6: the same global batch of 4 throughout.
    ASSERT_EQ (runIctus ("train-diffusion" + common + " --batch 4 --steps 2 --out " + dir + "/parts.ictus").exitCode,
               0);
    const auto middle = runIctus ("launch --nproc 2 --master-port 0 -- train-diffusion" + common
                                  + " --batch 2 --steps 4 --resume --out " + dir + "/parts.ictus");
    ASSERT_EQ (middle.exitCode, 0) << middle.err;
    EXPECT_NE (middle.out.find ("resumed"), std::string::npos) << middle.out;
    ASSERT_EQ (
        runIctus ("train-diffusion" + common + " --batch 4 --steps 6 --resume --out " + dir + "/parts.ictus").exitCode,
        0);
    const double difference = largestDifference (dir + "/whole.ictus", dir + "/parts.ictus");
    std::printf ("1 -> 2 -> 1 processes, resumed, against one uninterrupted process: largest difference %.3g\n",
                 difference);
    EXPECT_LE (difference, weightTolerance);

    // Another global batch: the run goes on from the batch holding the next item it had not seen.
    ASSERT_EQ (runIctus ("train-diffusion" + common + " --batch 2 --steps 3 --out " + dir + "/small.ictus").exitCode,
               0);
    const auto bigger = runIctus ("launch --nproc 2 --master-port 0 -- train-diffusion" + common
                                  + " --batch 2 --steps 5 --resume --out " + dir + "/small.ictus");
    ASSERT_EQ (bigger.exitCode, 0) << bigger.err;
    EXPECT_NE (bigger.out.find ("resuming with a global batch of 4 instead of 2: epoch 0 from item 4"),
               std::string::npos)
        << bigger.out;
}

/** The loss a training log gives for its first step. */
double firstLoss (const std::string& log)
{
    std::ifstream in (log);
    std::string line;
    std::getline (in, line);
    return nlohmann::json::parse (line).at ("loss").get<double>();
}

TEST (Distributed, TheContrastiveStageOfTwoProcessesNormalisesWithTheGlobalBatchAndStaysWithinRoundingOfOneProcess)
{
    // Its BatchNorms take the statistics of both processes' halves (SyncBatchNorm): the first step's loss is one
    // process's to float rounding (measured 7e-6 relative; each process's own statistics gave 1.1e-2, and weights
    // 0.88 apart after 4 steps). Later steps part as far as rounding makes Adam's early steps part: measured 0.096,
    // where the same run on 2 threads instead of 1 parts by 0.056.
    const auto dir = test::tempDir ("dist-contrastive");
    test::writeTinyDataset (dir + "/data", 8, 1, 0, 12);
    const auto common = " --data " + dir + "/data --window 6 --clip-seconds 2 --workers 1 --pairs hard --log-every 1";
    ASSERT_EQ (runIctus ("train-contrastive" + std::string (common) + " --threads 1 --batch 8 --steps 4 --out " + dir
                         + "/one.ictus")
                   .exitCode,
               0);
    ASSERT_EQ (runIctus ("train-contrastive" + std::string (common) + " --threads 2 --batch 8 --steps 4 --out " + dir
                         + "/threads.ictus")
                   .exitCode,
               0);
    ASSERT_EQ (runIctus ("train-contrastive" + std::string (common)
                         + " --threads 1 --batch 8 --steps 4 --lr 1e-30 --out " + dir + "/start.ictus")
                   .exitCode,
               0);
    const auto two = runIctus ("launch --nproc 2 --master-port 0 -- train-contrastive" + std::string (common)
                               + " --threads 1 --batch 4 --steps 4 --out " + dir + "/two.ictus");
    ASSERT_EQ (two.exitCode, 0) << two.err;
    const double first = firstLoss (dir + "/one.ictus.log.jsonl"),
                 firstOfTwo = firstLoss (dir + "/two.ictus.log.jsonl");
    const double moved = distance (dir + "/start.ictus", dir + "/one.ictus", "running_");
    const double rounding = distance (dir + "/one.ictus", dir + "/threads.ictus", "running_");
    const double parted = distance (dir + "/one.ictus", dir + "/two.ictus", "running_");
    std::printf ("contrastive, 2 x 4 against 1 x 8: first loss %.7f against %.7f; after 4 steps %.4g apart (2 threads "
                 "instead of 1: %.4g; "
                 "training moved them %.4g)\n",
                 firstOfTwo, first, parted, rounding, moved);
    EXPECT_NEAR (firstOfTwo, first, 1e-4 * first);
    EXPECT_LT (parted, 4.0 * rounding + 1e-6 * moved);

    // A job resumes the contrastive stage too (rank 0's checkpoint has trained BatchNorm statistics the others lack).
    const auto resumed = runIctus ("launch --nproc 2 --master-port 0 -- train-contrastive" + std::string (common)
                                   + " --threads 1 --batch 4 --steps 6 --resume --out " + dir + "/two.ictus");
    EXPECT_EQ (resumed.exitCode, 0) << resumed.err;
    EXPECT_NE (resumed.out.find ("resumed"), std::string::npos) << resumed.out;
}

TEST (Distributed, ARankThatDiesMakesTheOthersFailWithAClearErrorWithinTheTimeout)
{
    const auto dir = test::tempDir ("dist-death");
    const auto common = prepare (dir);
    const int port = cli::freePort();
    startRankOne (port, "train-diffusion" + common + " --batch 2 --steps 1000000 --out " + dir + "/m.ictus",
                  "timeout -s KILL 12");
    const auto start = std::chrono::steady_clock::now();
    const auto r =
        runIctusWith (jobOf (0, port), "train-diffusion" + common
                                           + " --batch 2 --steps 1000000 --dist-timeout 120 --out " + dir + "/m.ictus");
    const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now() - start).count();
    ASSERT_NE (r.err.find ("error: "), std::string::npos) << r.err;
    expectCleanError ({ r.exitCode, r.out, r.err.substr (r.err.find ("error: ")) },
                      "distributed training, rank 0 of 2"); // after progress lines
    EXPECT_NE (r.err.find ("a process of the job stopped"), std::string::npos) << r.err;
    EXPECT_LT (seconds, 60.0) << "a dead peer is noticed at once, not after the timeout";
}

TEST (Distributed, EveryRankRefusesAResumeThatRankZeroRefusesGivingItsReason)
{
    const auto dir = test::tempDir ("dist-refused-resume");
    const auto common = prepare (dir);
    ASSERT_EQ (runIctus ("train-diffusion" + common + " --batch 2 --steps 2 --out " + dir + "/m.ictus").exitCode, 0);
    const int port = cli::freePort();
    const auto resume = "train-diffusion" + common + " --batch 2 --steps 4 --lr 1e-3 --resume --dist-timeout 120 --out "
                        + dir + "/m.ictus";
    startRankOne (port, resume, {}, 0);
    const auto r = runIctusWith (jobOf (1, port), resume); // rank 1 does not check: it is told rank 0's verdict
    expectCleanError (r, "--resume would not continue this run (the learning rate at step 2");
    EXPECT_EQ (r.out.find (" clips, "), std::string::npos) << "refused before reading the data: " << r.out;
}

TEST (Distributed, RanksRunningDifferentCommandsAreRefusedAtStartNamingTheDifference)
{
    const auto dir = test::tempDir ("dist-mismatch");
    const auto common = prepare (dir);
    const int port = cli::freePort();
    startRankOne (port, "train-diffusion" + common + " --batch 2 --steps 3 --lr 1e-3 --out " + dir + "/m.ictus");
    const auto r =
        runIctusWith (jobOf (0, port), "train-diffusion" + common + " --batch 2 --steps 3 --out " + dir + "/m.ictus");
    expectCleanError (r, "rank 1's command and data differs from rank 0's");
    EXPECT_NE (r.err.find ("lr: rank 0 0.0002, rank 1 0.001"), std::string::npos) << r.err;
    EXPECT_FALSE (fs::exists (dir + "/m.ictus"));
}

TEST (Distributed, ARankWaitingForAPeerThatNeverComesFailsAfterTheTimeout)
{
    const auto dir = test::tempDir ("dist-alone");
    test::writeTinyDataset (dir + "/data", 4, 0, 0, 6);
    const auto r = runIctusWith (jobOf (0, cli::freePort()),
                                 "train-contrastive --data " + dir + "/data --out " + dir
                                     + "/m.ictus --steps 2 --batch 2 --window 6 --clip-seconds 2 --dist-timeout 2");
    expectCleanError (r, "the rendezvous at 127.0.0.1:");
    EXPECT_NE (r.err.find ("2 s passed"), std::string::npos) << r.err;
    expectCleanError (
        runIctusWith ("RANK=2 WORLD_SIZE=2", "train-contrastive --data " + dir + "/data --out " + dir + "/m.ictus"),
        "rank 2 is not below the world size 2");
    expectCleanError (runIctus ("train-contrastive --data " + dir + "/data --out " + dir
                                + "/m.ictus --world-size 2 --master nowhere"),
                      "--master nowhere: expected ADDRESS:PORT");
}

TEST (Distributed, LaunchRefusesWhatIsNotATrainingCommandAndReportsAFailedProcess)
{
    expectCleanError (runIctus ("launch --nproc 2 -- info x.ictus"), "'info' is not a training command");
    expectCleanError (runIctus ("launch --nproc 2"), "command");
    const auto distill = runIctus ("launch --nproc 2 --master-port 0 -- distill --data /nonexistent --out x.ictus");
    EXPECT_EQ (distill.err.find ("not a training command"), std::string::npos) << "distill is one: " << distill.err;
    EXPECT_NE (distill.err.find ("--data: Directory does not exist"), std::string::npos) << distill.err;
    expectCleanError (runIctus ("launch --nproc 2 -- train-diffusion --data x --out x.ictus --rank 0"),
                      "--rank is launch's to give each process");
    expectCleanError (runIctus ("launch --nproc 2 train-diffusion --data x --out x.ictus --val-batches 2"),
                      "the training command and its options go after --");
    const auto failed =
        runIctus ("launch --nproc 2 --master-port 0 -- train-diffusion --data /nonexistent --out x.ictus");
    EXPECT_NE (failed.exitCode, 0);
    EXPECT_NE (failed.err.find ("--data: Directory does not exist"), std::string::npos) << failed.err;
    EXPECT_NE (failed.err.find ("launch: rank "), std::string::npos) << failed.err;
}

TEST (Distributed, CtrlCToTheLauncherStopsEveryProcessAfterTheSameStepAndRankZeroSaves)
{
    const auto dir = test::tempDir ("dist-interrupt");
    const auto common = prepare (dir);
    const auto script = "sh -c '" + std::string (ICTUS_EXECUTABLE)
                        + " launch --nproc 2 --master-port 0 -- train-diffusion" + common
                        + " --batch 2 --steps 1000000 --out " + dir + "/m.ictus >" + dir + "/out 2>" + dir
                        + "/err & p=$!; " + "for i in $(seq 600); do [ -s " + dir
                        + "/m.ictus.log.jsonl ] && break; sleep 0.2; done; " // training has begun
                        + "sleep 1; kill -INT $p; wait $p; echo $? >" + dir + "/status'";
    ASSERT_EQ (std::system (script.c_str()), 0);
    const auto slurp = [] (const std::string& path)
    {
        std::ifstream in (path);
        return std::string ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char>());
    };
    EXPECT_EQ (slurp (dir + "/status"), "130\n")
        << slurp (dir + "/err"); // interrupted, saved: as a shell reports Ctrl-C
    EXPECT_EQ (slurp (dir + "/err").find ("launch: rank"), std::string::npos) << "no process failed";
    const auto out = slurp (dir + "/out");
    const auto saved = out.find ("interrupted: saved " + dir + "/m.ictus at step ");
    ASSERT_NE (saved, std::string::npos) << out;
    const auto step = std::stoll (out.substr (out.find ("at step ", saved) + 8));
    EXPECT_EQ (loadCheckpoint (dir + "/m.ictus").metadata.at ("training").at ("step").get<int64_t>(), step);
    EXPECT_EQ (loadCheckpoint (dir + "/m.ictus").metadata.at ("training").at ("world_size").get<int>(), 2);
}
