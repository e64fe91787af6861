#pragma once

// How a Request becomes the engine's options, in one place: its defaults resolved by the model (guidance), each
// option checked with one clear error, the given beats moved to the excerpt. Engine code only (includes libtorch).

#include "diffusion/DiffusionModel.h"
#include "ictus/Conductor.h"

namespace ictus
{

/** The guidance the sampler uses with a model of this config: the request's, else suggestedGuidance, for a model
    trained for guidance; 1 for the others, which take only the guidance they have (a distilled model's, in its
    weights, or none); ictus::Error for another. */
float resolvedGuidance (const Request& request, const DiffusionModelConfig& config);

/** The guidance the motion is conducted at: resolvedGuidance, or a distilled model's, held in its weights. */
float conductedGuidance (const Request& request, const DiffusionModelConfig& config);

/** The steps a request gets with a model of this config: its own, else a distilled model's own count, else
    defaultSteps. */
int resolvedSteps (const Request& request, const DiffusionModelConfig& config);

/** Throws ictus::Error for the first option out of range (steps, guidance and its interval, eta, window, overlap,
    excerpt, beats), each with its own message; returns the resolved guidance. */
float validateRequest (const Request& request, const DiffusionModelConfig& config);

/** Throws ictus::Error unless the excerpt's start and duration are finite and >= 0 (what listen needs of a request). */
void validateExcerpt (const Request& request);

/** The long-form options of a valid request. */
LongFormOptions longFormOptions (const Request& request, const DiffusionModelConfig& config);

/** The given beats moved to an excerpt starting at `start` s (those more than 1 s before it dropped); ictus::Error
    when beats were given to a model that does not follow them or fewer than two lie in its `seconds` of music. */
BeatGrid beatsForExcerpt (const Request& request, double start, double seconds, const DiffusionModelConfig& config);

} // namespace ictus
