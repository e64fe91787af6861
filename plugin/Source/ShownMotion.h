#pragma once

#include "core/Types.h"

#include <memory>
#include <mutex>

namespace ictus
{

/** The motion as the editor draws it and the exports write it: with presentation on, the worker's motion smoothed
    and with its limbs held (engine/data/Presentation.h, as `ictus generate` writes it), computed once per new
    motion or setting rather than once per painted frame. Not for the audio thread. */
class ShownMotion
{
public:
    /** `raw` presented when `present`, else `raw` itself; null stays null. */
    std::shared_ptr<const Motion> of (std::shared_ptr<const Motion> raw, bool present);

private:
    std::mutex lock;
    std::shared_ptr<const Motion> source, shown; // the last motion presented, and how it is shown
};

} // namespace ictus
