#include "core/Threads.h"

#include <torch/torch.h>

namespace ictus
{

int setThreadCount (int threads)
{
    // Debian's libtorch starts with one intra-op thread; always set it explicitly.
    const int wanted = threads > 0 ? threads : hardwareThreads();
    if (torch::get_num_threads() != wanted)
        torch::set_num_threads (wanted);
    return torch::get_num_threads();
}

} // namespace ictus
