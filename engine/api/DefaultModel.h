#pragma once

// Where the bundled default model is looked for (ictus/Conductor.h's defaultModelPath), in one place for the CLI and
// the plugin.

#include <string>
#include <vector>

namespace ictus
{

/** The places defaultModelPath looks, in order: $ICTUS_DEFAULT_MODEL alone when set, else paths relative to the
    folder of the program or shared object holding the engine, then the source tree it was built from. */
std::vector<std::string> defaultModelCandidates();

/** The candidates as one line for a message. */
std::string defaultModelPlaces();

} // namespace ictus
