#include "core/Threads.h"

#include <torch/torch.h>

#include <thread>

namespace ictus
{

int hardwareThreads()
{
    auto n = static_cast<int> (std::thread::hardware_concurrency());
    return n > 0 ? n : 1;
}

int setThreadCount (int threads)
{
    // Debian's libtorch starts with one intra-op thread; always set it explicitly.
    const int wanted = threads > 0 ? threads : hardwareThreads();
    if (torch::get_num_threads() != wanted)
        torch::set_num_threads (wanted);
    return torch::get_num_threads();
}

} // namespace ictus
