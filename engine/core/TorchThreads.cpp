#include "core/Threads.h"

#include <torch/torch.h>

#include <dlfcn.h>
#include <malloc.h>

namespace ictus
{
namespace
{
/** OpenBLAS's threading model when libtorch's BLAS is OpenBLAS: 0 sequential, 1 pthreads, 2 OpenMP; -1 otherwise. */
int openBlasParallelism()
{
    using Query = int (*)();
    static const int parallelism = []
    {
        auto query = reinterpret_cast<Query> (dlsym (RTLD_DEFAULT, "openblas_get_parallel"));
        return query != nullptr ? query() : -1;
    }();
    return parallelism;
}

void setOpenBlasThreads (int threads)
{
    using Setter = void (*) (int);
    if (auto set = reinterpret_cast<Setter> (dlsym (RTLD_DEFAULT, "openblas_set_num_threads")))
        set (threads);
}

/** Tensors of several MB are allocated and freed at every step; glibc's defaults hand them back to the kernel, and
    the next step pays a page fault per 4 KB (measured: 85 ms of a 166 ms product, with a fresh 44 MB output). */
void retainFreedMemory()
{
    mallopt (M_MMAP_THRESHOLD, 64 << 20);
    mallopt (M_TRIM_THRESHOLD, 512 << 20);
}

} // namespace

// OpenBLAS's pthreads and libgomp's spinning workers fight for the same cores: with both at 2 threads a paper
// preset denoiser call took 719 ms, with libtorch's pool at 1 thread (OpenBLAS still at 2) 128 ms. Convolutions
// want libtorch's pool (the music encoder: 448 ms at 2 threads, 812 ms at 1), so only the sampling loop narrows it.
ScopedBlasThreading::ScopedBlasThreading() : previous (torch::get_num_threads())
{
    if (previous > 1 && openBlasParallelism() == 1)
        torch::set_num_threads (1);
}

ScopedBlasThreading::~ScopedBlasThreading()
{
    if (torch::get_num_threads() != previous)
        torch::set_num_threads (previous);
}

int setThreadCount (int threads)
{
    const int wanted = threads > 0 ? threads : hardwareThreads();
    retainFreedMemory();
    setOpenBlasThreads (wanted);
    if (torch::get_num_threads() != wanted) // Debian's libtorch starts with one: always set it explicitly
        torch::set_num_threads (wanted);
    return torch::get_num_threads();
}

} // namespace ictus
