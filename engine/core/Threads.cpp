#include "core/Threads.h"

#include <thread>

namespace ictus
{

int hardwareThreads()
{
    auto n = static_cast<int> (std::thread::hardware_concurrency());
    return n > 0 ? n : 1;
}

bool nativeBfloat16()
{
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    static const bool has = __builtin_cpu_supports ("avx512bf16");
    return has;
#else
    return false;
#endif
}

} // namespace ictus
