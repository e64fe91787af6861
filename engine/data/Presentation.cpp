#include "ictus/Presentation.h"

#include "data/Skeleton.h"
#include "data/Smoothing.h"

namespace ictus
{

Motion presentMotion (const Motion& motion, const Presentation& how)
{
    auto shown = how.smooth ? smoothing::smoothMotion (motion) : motion;
    return how.holdLimbs ? skeleton::keepLimbLengths (shown) : shown;
}

} // namespace ictus
