#pragma once

namespace ictus::cli
{

/** Installs SIGINT/SIGTERM handlers that only set a flag, so a long run can save and exit cleanly. */
void installInterruptHandlers();

/** True once SIGINT or SIGTERM arrived (a second signal ends the process at once). */
bool interruptRequested();

} // namespace ictus::cli
