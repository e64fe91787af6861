#include "support/Interrupt.h"

#include <atomic>
#include <csignal>
#include <unistd.h>

namespace ictus::cli
{

namespace
{
std::atomic<bool> requested { false };

extern "C" void onSignal (int signal)
{
    if (requested.exchange (true))
        ::_exit (128 + signal);
    const char message[] = "\ninterrupted: saving a checkpoint, then stopping (press again to quit at once)\n";
    [[maybe_unused]] auto written = ::write (2, message, sizeof message - 1);
}
} // namespace

void installInterruptHandlers()
{
    struct sigaction action
    {
    };
    action.sa_handler = onSignal;
    sigemptyset (&action.sa_mask);
    ::sigaction (SIGINT, &action, nullptr);
    ::sigaction (SIGTERM, &action, nullptr);
}

bool interruptRequested()
{
    return requested.load();
}

} // namespace ictus::cli
