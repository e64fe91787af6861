// `ictus launch --nproc N -- train-diffusion ...`: N training processes of one data-parallel job on this machine.
#include "commands/Commands.h"
#include "distributed/Launcher.h"
#include "support/Checks.h"

#include <unistd.h>

#include <climits>

namespace ictus::cli
{

namespace
{
std::string thisExecutable()
{
    char path[PATH_MAX];
    const auto n = ::readlink ("/proc/self/exe", path, sizeof path - 1);
    return n > 0 ? std::string (path, std::size_t (n)) : std::string ("ictus");
}
} // namespace

void addLaunchCommand (CLI::App& app)
{
    auto* command = app.add_subcommand (
        "launch", "Run a training command as N data-parallel processes (torchrun's variables; --batch is per process)");
    auto options = std::make_shared<LaunchOptions>();
    command->add_option ("--nproc", options->processes, "Processes on this machine")
        ->check (positive())
        ->capture_default_str();
    command->add_option ("--nnodes", options->nodes, "Machines in the job, each started with its --node-rank")
        ->check (positive())
        ->capture_default_str();
    command->add_option ("--node-rank", options->nodeRank, "Which machine this is (0 runs rank 0)")
        ->check (nonNegative())
        ->capture_default_str();
    command->add_option ("--master-addr", options->masterAddress, "Address of the machine of rank 0")
        ->capture_default_str();
    command
        ->add_option ("--master-port", options->masterPort,
                      "Port of rank 0's store (0: any free one, one machine only)")
        ->check (CLI::Range (0, 65535))
        ->capture_default_str();
    command->add_option ("command", options->command, "The training command and its options, after --")->required();
    command->callback (
        [options]
        {
            options->executable = thisExecutable();
            if (const int code = launch (*options); code != 0)
                throw CLI::RuntimeError (code);
        });
}

} // namespace ictus::cli
