#pragma once

namespace ictus::cli
{

/** Installs the command's default SIGINT/SIGTERM/SIGHUP handlers: they remove the temporary files of the writes under
   way (the files they would have replaced stay as they were), say so and end the process as the signal does. */
void installCleanupOnInterrupt();

/** Installs SIGINT/SIGTERM handlers that only set a flag, so a long run can save and exit cleanly (a second signal
    ends it as installCleanupOnInterrupt's do). */
void installInterruptHandlers();

/** True once SIGINT or SIGTERM arrived (a second signal ends the process at once). */
bool interruptRequested();

} // namespace ictus::cli
