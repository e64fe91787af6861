#pragma once

// `ictus launch`: torchrun's single-machine part. Starts one training process per slot with the variables the
// trainer reads (RANK, LOCAL_RANK, WORLD_SIZE, LOCAL_WORLD_SIZE, MASTER_ADDR, MASTER_PORT), forwards Ctrl-C to
// them once, and stops the rest when one fails. Several machines: each runs it with its --node-rank.

#include <string>
#include <vector>

namespace ictus::cli
{

/** What to start. */
struct LaunchOptions
{
    int processes = 1;           ///< on this machine
    int nodes = 1, nodeRank = 0; ///< machines in the job, and which one this is
    std::string masterAddress = "127.0.0.1";
    int masterPort = 29500;           ///< 0: a free port of this machine (one machine only)
    std::string executable;           ///< the ictus to run (this one)
    std::vector<std::string> command; ///< its arguments, e.g. train-diffusion --data ...
    double graceSeconds = 30.0;       ///< after a failure, how long the others have before they are killed
};

/** Runs the processes to the end; returns 0 when all succeeded, else the first failure's exit status (128 + signal
    for a process that a signal ended). Throws ictus::Error when the options or a start fail. */
int launch (LaunchOptions options);

/** A TCP port of this machine that nobody listens on now. */
int freePort();

} // namespace ictus::cli
