#pragma once

#include "ictus/Types.h"

/** How generated motion is prepared for the eye: `ictus generate`'s files and the evaluation's "as shown" rows. */
namespace ictus
{

/** What presentMotion does. */
struct Presentation
{
    bool smooth = true; ///< Savitzky-Golay smoothing, window 19, order 5 (the reference renderer's, §8)
    bool holdLimbs =
        true; ///< then arms and face at their mean lengths (skeleton::keepLimbLengths), as a rigid rig shows them
};

/** The motion as presented: smoothed, then limbs held, each when asked. */
Motion presentMotion (const Motion& motion, const Presentation& how);

} // namespace ictus
