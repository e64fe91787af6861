#pragma once

#include "ExportControl.h"
#include "ictus/Types.h"

#include <string>

namespace ictus
{

/** Writes motion as .npy, float32 (frames, 13, 2), the ConductorMotion100 layout (readable by numpy and core/Npy.h). */
void exportNpy (const std::string& path, const Motion& motion);

/** Writes motion as CSV: a header "time,nose_x,nose_y,...", then one row a frame: seconds, then x, y per joint. */
void exportCsv (const std::string& path, const Motion& motion, const ExportControl& control = {});

/** Writes motion as JSON: {"format", "fps", "frames", "joints": [names], "coordinates", "made_by" (madeBy, a JSON
 * object's text, when given: what made the motion), "motion": [[[x, y] x 13] per frame]}. */
void exportJson (const std::string& path, const Motion& motion, const ExportControl& control = {},
                 const std::string& madeBy = {});

/** Writes motion in the format its extension names (.npy, .csv, .json, .glb, .gltf); throws for any other. */
void exportMotion (const std::string& path, const Motion& motion, const ExportControl& control = {});

} // namespace ictus
