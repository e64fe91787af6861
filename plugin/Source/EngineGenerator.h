#pragma once

#include "MotionGenerator.h"

namespace ictus
{

/** The model loader the plugin uses: the engine's Conductor facade with the streaming mel when the engine is
    built in (ICTUS_HAVE_ENGINE), otherwise a loader that refuses every file with that reason. */
GeneratorFactory defaultGeneratorFactory();

} // namespace ictus
