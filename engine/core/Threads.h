#pragma once

namespace ictus
{

/** Sets libtorch's intra-op and OpenBLAS's thread counts once for the process (0: all cores) and keeps freed
    memory for reuse instead of returning it to the kernel. Returns the count in use. (Defined in
    ictus_core_torch, which every libtorch module links; the plugin leaves the host's process alone.) */
int setThreadCount (int threads = 0);

/** While alive, libtorch's own intra-op ops run on the calling thread alone when the BLAS runs its own pthreads
    (OpenBLAS's pthreads build), so the two thread pools do not compete for the cores during a loop of many
    mid-sized matrix products such as the denoiser's. Does nothing with any other BLAS. */
class ScopedBlasThreading
{
public:
    ScopedBlasThreading();
    ~ScopedBlasThreading();
    ScopedBlasThreading (const ScopedBlasThreading&) = delete;
    ScopedBlasThreading& operator= (const ScopedBlasThreading&) = delete;

private:
    int previous = 0;
};

/** The number of hardware threads of this machine (at least 1). */
int hardwareThreads();

/** Whether this CPU multiplies bfloat16 matrices natively (x86 AVX512-BF16), where they run about 3x faster than
    float32 ones; elsewhere bfloat16 products are emulated and slower, so callers keep float32. */
bool nativeBfloat16();

} // namespace ictus
