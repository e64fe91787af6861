#include "support/Interrupt.h"

#include "core/AtomicFile.h"

#include <atomic>
#include <csignal>
#include <initializer_list>
#include <pthread.h>
#include <unistd.h>

namespace ictus::cli
{

namespace
{
std::atomic<bool> requested { false };

/** Removes the writes' temporary files, says so, and ends the process as the signal would have. */
void endOnSignal (int signal)
{
    ictus::removeTemporaryFilesNow();
    const char message[] = "\ninterrupted: stopped, no file left half-written (one being replaced is kept as it was)\n";
    [[maybe_unused]] auto written = ::write (2, message, sizeof message - 1);
    ::signal (signal, SIG_DFL);
    sigset_t only;
    sigemptyset (&only);
    sigaddset (&only, signal);
    ::pthread_sigmask (SIG_UNBLOCK, &only, nullptr); // blocked while its handler runs: raised, it would only pend
    ::raise (signal);
    ::_exit (128 + signal);
}

extern "C" void onCleanupSignal (int signal)
{
    endOnSignal (signal);
}

extern "C" void onSignal (int signal)
{
    if (requested.exchange (true))
        endOnSignal (signal);
    const char message[] = "\ninterrupted: saving a checkpoint, then stopping (press again to quit at once)\n";
    [[maybe_unused]] auto written = ::write (2, message, sizeof message - 1);
}
/** Puts `handler` on each signal; keepIgnored: a signal ignored as the process came (nohup, a shell's background
    job) stays ignored. */
void install (void (*handler) (int), std::initializer_list<int> signals, bool keepIgnored)
{
    struct sigaction action
    {
    };
    action.sa_handler = handler;
    sigemptyset (&action.sa_mask);
    for (int signal : signals)
    {
        struct sigaction before
        {
        };
        ::sigaction (signal, nullptr, &before);
        if (! keepIgnored || before.sa_handler != SIG_IGN)
            ::sigaction (signal, &action, nullptr);
    }
}
} // namespace

void installCleanupOnInterrupt()
{
    install (onCleanupSignal, { SIGINT, SIGTERM, SIGHUP }, true);
}

void installInterruptHandlers()
{
    install (onSignal, { SIGINT, SIGTERM }, false); // as before: a training run takes Ctrl-C even when ignored
}

bool interruptRequested()
{
    return requested.load();
}

} // namespace ictus::cli
