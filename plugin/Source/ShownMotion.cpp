#include "ShownMotion.h"

#include "data/Presentation.h"

namespace ictus
{

std::shared_ptr<const Motion> ShownMotion::of (std::shared_ptr<const Motion> raw, bool present)
{
    if (raw == nullptr || ! present)
        return raw;
    std::lock_guard<std::mutex> guard (lock);
    if (raw != source)
    {
        shown = std::make_shared<const Motion> (presentMotion (*raw, Presentation {}));
        source = std::move (raw);
    }
    return shown;
}

} // namespace ictus
