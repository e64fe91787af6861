#pragma once

namespace ictus
{

/** Sets libtorch's intra-op thread count once for the process; 0 means all cores. Returns the count in use.
    (Defined in ictus_core_torch, which every libtorch module links.) */
int setThreadCount (int threads = 0);

/** The number of hardware threads of this machine (at least 1). */
int hardwareThreads();

} // namespace ictus
