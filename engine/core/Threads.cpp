#include "core/Threads.h"

#include <thread>

namespace ictus
{

int hardwareThreads()
{
    auto n = static_cast<int> (std::thread::hardware_concurrency());
    return n > 0 ? n : 1;
}

} // namespace ictus
