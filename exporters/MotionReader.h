#pragma once

#include "ictus/Types.h"

#include <string>

namespace ictus
{

/**
 * Reads motion from a file in any layout the raw exporters write, chosen by its extension: .npy ((frames, 13, 2),
 * float32 or float64, as ConductorMotion100's motion.npy and `ictus generate`'s .npy), .json (the "ictus-motion"
 * format of exportJson) or .csv (exportCsv's: a header "time,nose_x,...", then one row a frame). Throws ictus::Error
 * naming the file, with what was expected and what was found, for a file that is missing, of another type or shape,
 * empty, at another frame rate, or holds a non-finite coordinate.
 */
Motion readMotionFile (const std::string& path);

} // namespace ictus
