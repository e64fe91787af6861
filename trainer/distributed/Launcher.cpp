#include "distributed/Launcher.h"
#include "ictus/Error.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

namespace ictus::cli
{

namespace
{
std::atomic<int> pendingSignal { 0 };

void onSignal (int signal)
{
    pendingSignal.store (signal);
}

struct Child
{
    int rank = 0;
    pid_t pid = -1;
    bool running = true;
};

[[noreturn]] void execChild (const LaunchOptions& o, int localRank)
{
    ::setpgid (0, 0);                    // Ctrl-C reaches the launcher alone, which forwards it once
    ::prctl (PR_SET_PDEATHSIG, SIGTERM); // and a launcher that dies takes its processes with it
    const auto set = [] (const char* name, const std::string& value) { ::setenv (name, value.c_str(), 1); };
    set ("RANK", std::to_string (o.nodeRank * o.processes + localRank));
    set ("LOCAL_RANK", std::to_string (localRank));
    set ("WORLD_SIZE", std::to_string (o.nodes * o.processes));
    set ("LOCAL_WORLD_SIZE", std::to_string (o.processes));
    set ("MASTER_ADDR", o.masterAddress);
    set ("MASTER_PORT", std::to_string (o.masterPort));
    std::vector<char*> argv;
    argv.push_back (const_cast<char*> (o.executable.c_str()));
    for (const auto& a : o.command)
        argv.push_back (const_cast<char*> (a.c_str()));
    argv.push_back (nullptr);
    ::execv (o.executable.c_str(), argv.data());
    std::fprintf (stderr, "error: launch: cannot run %s: %s\n", o.executable.c_str(), std::strerror (errno));
    std::_Exit (127);
}

int statusCode (int status)
{
    return WIFEXITED (status) ? WEXITSTATUS (status) : 128 + WTERMSIG (status);
}

std::string describeStatus (int status)
{
    return WIFEXITED (status) ? "exited with status " + std::to_string (WEXITSTATUS (status))
                              : "was ended by signal " + std::to_string (WTERMSIG (status)) + " ("
                                    + strsignal (WTERMSIG (status)) + ")";
}

void signalAll (std::vector<Child>& children, int signal)
{
    for (const auto& c : children)
        if (c.running)
            ::kill (c.pid, signal);
}

void check (const LaunchOptions& o)
{
    if (o.processes < 1 || o.nodes < 1 || o.nodeRank < 0 || o.nodeRank >= o.nodes)
        throw Error ("launch: --nproc and --nnodes must be at least 1 and --node-rank below --nnodes");
    if (o.command.empty())
        throw Error ("launch: no command to run (ictus launch --nproc 2 -- train-diffusion ...)");
    if (o.command.front().rfind ("train-", 0) != 0 && o.command.front() != "distill")
        throw Error ("launch: '" + o.command.front()
                     + "' is not a training command (train-contrastive, train-diffusion, train-beats, distill)");
    for (const auto& word : o.command)
        for (const char* own : { "--rank", "--world-size", "--master" })
            if (word == own || word.rfind (std::string (own) + "=", 0) == 0)
                throw Error ("launch: " + std::string (own)
                             + " is launch's to give each process: leave it out of the training command");
    if (o.masterPort == 0 && o.nodes > 1)
        throw Error ("launch: a job of several machines needs an agreed --master-port");
}
} // namespace

int freePort()
{
    const int s = ::socket (AF_INET, SOCK_STREAM, 0);
    sockaddr_in address {};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl (INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    if (s < 0 || ::bind (s, reinterpret_cast<sockaddr*> (&address), sizeof address) != 0
        || ::getsockname (s, reinterpret_cast<sockaddr*> (&address), &length) != 0)
    {
        if (s >= 0)
            ::close (s);
        throw Error (std::string ("launch: no free port: ") + std::strerror (errno));
    }
    ::close (s);
    return ntohs (address.sin_port);
}

int launch (LaunchOptions o)
{
    check (o);
    if (o.masterPort == 0)
        o.masterPort = freePort();
    std::fflush (nullptr);
    std::signal (SIGINT, onSignal);
    std::signal (SIGTERM, onSignal);
    std::signal (SIGHUP, onSignal);
    std::vector<Child> children;
    for (int local = 0; local < o.processes; ++local)
    {
        const pid_t pid = ::fork();
        if (pid < 0)
        {
            signalAll (children, SIGTERM);
            throw Error (std::string ("launch: cannot start a process: ") + std::strerror (errno));
        }
        if (pid == 0)
            execChild (o, local);
        children.push_back ({ o.nodeRank * o.processes + local, pid, true });
    }
    int result = 0, left = int (children.size());
    bool interrupted = false, stoppedAsAsked = false; // the launcher passed on a signal; a process saved and gave 130
    auto failedAt = std::chrono::steady_clock::time_point::max();
    while (left > 0)
    {
        if (const int signal = pendingSignal.exchange (0); signal != 0)
            signalAll (children, signal), interrupted = true;
        if (failedAt != std::chrono::steady_clock::time_point::max()
            && std::chrono::steady_clock::now() - failedAt > std::chrono::duration<double> (o.graceSeconds))
            signalAll (children, SIGKILL);
        int status = 0;
        const pid_t pid = ::waitpid (-1, &status, WNOHANG);
        if (pid <= 0)
        {
            std::this_thread::sleep_for (std::chrono::milliseconds (20));
            continue;
        }
        for (auto& c : children)
            if (c.pid == pid && c.running)
            {
                c.running = false;
                --left;
                if (interrupted && statusCode (status) == 128 + SIGINT)
                {
                    stoppedAsAsked = true; // the others stop after the same step, rank 0 saving
                    continue;
                }
                if (statusCode (status) != 0 && result == 0)
                {
                    result = statusCode (status);
                    std::fprintf (stderr, "launch: rank %d %s; stopping the other %d process%s\n", c.rank,
                                  describeStatus (status).c_str(), left, left == 1 ? "" : "es");
                    signalAll (children, SIGTERM);
                    failedAt = std::chrono::steady_clock::now();
                }
            }
    }
    return result != 0 ? result : stoppedAsAsked ? 128 + SIGINT : 0;
}

} // namespace ictus::cli
