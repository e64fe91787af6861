#pragma once

// The processes of a data-parallel training job, on PyTorch's c10d: rendezvous through a TCPStore, collectives
// through ProcessGroupGloo on the CPU. A world of one process does no communication at all. The c10d and Gloo
// headers stay in World.cpp.

#include <torch/types.h>

#include <memory>
#include <string>
#include <vector>

namespace ictus::cli
{

/** Where this process stands in a job: torchrun's variables (RANK, WORLD_SIZE, LOCAL_RANK, LOCAL_WORLD_SIZE,
    MASTER_ADDR, MASTER_PORT) or the trainer's flags, which win. */
struct WorldOptions
{
    int rank = 0, size = 1;
    int localRank = 0, localSize = 1; ///< this machine's processes (for the thread count)
    std::string masterAddress = "127.0.0.1";
    int masterPort = 29500;
    double timeoutSeconds = 300.0; ///< how long a collective or the rendezvous waits for a silent peer

    /** Whether more than one process takes part. */
    bool distributed() const { return size > 1; }
};

/** The flags of a training command that place it in a job (-1 / empty: from the environment). */
struct WorldFlags
{
    int rank = -1, size = -1;
    std::string master; ///< ADDR:PORT
    double timeoutSeconds = 300.0;
};

/** The options from the environment with the flags applied; throws ictus::Error on a bad value, naming it. */
WorldOptions resolveWorld (const WorldFlags& flags);

/** A c10d process group of the job's processes (or of this one alone). Collectives must be called in the same
    order on every rank; a failed one (a peer stopped, the network failed, the timeout passed) throws ictus::Error. */
class World
{
public:
    /** Joins the job: every rank connects to rank 0's TCPStore, then forms the Gloo group. */
    explicit World (const WorldOptions& options);
    ~World();

    World (const World&) = delete;
    World& operator= (const World&) = delete;

    /** This process's rank (0 for a single process). */
    int rank() const { return opts.rank; }

    /** The number of processes. */
    int size() const { return opts.size; }

    /** Whether this is rank 0, the one that logs and writes checkpoints. */
    bool isMain() const { return opts.rank == 0; }

    /** The options the world was made with. */
    const WorldOptions& options() const { return opts; }

    /** Sums contiguous tensors in place across ranks (all launched, then all waited for). */
    void sum (std::vector<torch::Tensor>& tensors, const std::string& what);

    /** Replaces the tensors with rank 0's in place. */
    void broadcast (std::vector<torch::Tensor>& tensors, const std::string& what);

    /** Rank 0's text on every rank. */
    std::string broadcastText (const std::string& text, const std::string& what);

    /** Refuses to go on (on every rank, with the same message) when this rank's value of `what` differs from rank
        0's. */
    void requireSame (const std::string& what, const std::string& value);

    /** Refuses to go on when the ranks' numbers differ by more than tolerance (relative): a check that weights
        agree. */
    void requireClose (const std::string& what, double value, double tolerance);

private:
    struct Group;
    WorldOptions opts;
    std::unique_ptr<Group> group;
};

} // namespace ictus::cli
