// The options every training command shares (TrainingArgs), data parallelism's among them.
#include "training/TrainingLoop.h"
#include "support/Checks.h"

#include <cstdio>

namespace ictus::cli
{

void addTrainingOptions (CLI::App& c, TrainingArgs& a)
{
    c.add_option ("--data", a.data, "Dataset root in ConductorMotion100 layout (train/, val/)")
        ->required()
        ->check (CLI::ExistingDirectory);
    c.add_option ("--out", a.out, "The checkpoint to write (also the periodic and resume checkpoint)")->required();
    c.add_flag ("--resume", a.resume, "Continue the run saved in --out exactly where it stopped");
    c.add_option ("--batch", a.batch, "Batch size")->check (positive())->capture_default_str();
    c.add_option ("--lr", a.lr, "Adam learning rate")->check (positive())->capture_default_str();
    c.add_option (
         "--lr-decay-from", a.lrDecayFrom,
         "Step after which the learning rate falls linearly to --lr-final at the last step (default: constant)")
        ->check (nonNegative());
    c.add_option ("--lr-final", a.lrFinal, "The learning rate of the last step with --lr-decay-from")
        ->check (nonNegative())
        ->capture_default_str();
    c.add_option ("--steps", a.steps, "Optimizer steps (0: use --epochs)")->check (nonNegative());
    c.add_option ("--epochs", a.epochs, "Epochs (when --steps is 0)")->check (nonNegative());
    c.add_option ("--window", a.windowSeconds, "Training window in seconds")->check (positive())->capture_default_str();
    c.add_option ("--clip", a.clip, "Gradient-norm clipping")->capture_default_str();
    c.add_option ("--ema", a.ema, "EMA decay of the weights (0 = off, e.g. 0.999)")->check (between (0.0, 0.99999));
    c.add_option ("--checkpoint-every", a.checkpointEvery, "Steps between checkpoints")
        ->check (positive())
        ->capture_default_str();
    c.add_option (
         "--keep-every", a.keepEvery,
         "Also keep the checkpoint of every multiple of this step, as OUT.stepN.ictus, to choose a step by its results")
        ->check (nonNegative());
    c.add_option ("--val-every", a.valEvery, "Steps between validation passes")
        ->check (positive())
        ->capture_default_str();
    c.add_option ("--val-batches", a.valBatches, "Batches per validation pass")
        ->check (positive())
        ->capture_default_str();
    c.add_option ("--log-every", a.logEvery, "Steps between log lines")->check (positive())->capture_default_str();
    c.add_option ("--seed", a.seed, "Seed of the data order and the noise")->capture_default_str();
    c.add_option ("--workers", a.workers, "Data loading threads")->check (positive())->capture_default_str();
    c.add_option ("--threads", a.threads, "libtorch intra-op threads (0 = all cores)")->check (nonNegative());
    c.add_option ("--device", a.device, "cpu or cuda")
        ->check (CLI::IsMember ({ "cpu", "cuda" }))
        ->capture_default_str();
    auto* g = "Data parallelism (default: torchrun's RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT; else one process)";
    c.add_option ("--rank", a.world.rank, "This process's rank in the job (0 logs and saves)")
        ->check (nonNegative())
        ->group (g);
    c.add_option ("--world-size", a.world.size, "The job's processes, on all machines; --batch is per process")
        ->check (positive())
        ->group (g);
    c.add_option ("--master", a.world.master,
                  "Rank 0's ADDRESS:PORT, where every process meets (default 127.0.0.1:29500)")
        ->group (g);
    c.add_option ("--dist-timeout", a.world.timeoutSeconds, "Seconds a process waits for a silent peer before failing")
        ->check (positive())
        ->capture_default_str()
        ->group (g);
    c.parse_complete_callback (
        [&a]
        {
            if (resolveWorld (a.world).rank != 0)
                std::freopen ("/dev/null", "w",
                              stdout); // rank 0 speaks for the job, from the start; errors still reach stderr
        });
}

} // namespace ictus::cli
