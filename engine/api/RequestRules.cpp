#include "api/RequestRules.h"

#include "core/Format.h"
#include "data/BeatFile.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cmath>

namespace ictus
{

float resolvedGuidance (const Request& request, const DiffusionModelConfig& config)
{
    if (config.guidanceTrained)
        return request.guidance.value_or (suggestedGuidance);
    const float folded = config.distilled ? config.distilled->guidance : 1.0f;
    const float g = request.guidance.value_or (folded);
    if (g != folded)
        throw Error (folded != 1.0f
                         ? "generate: this model is a distilled student with guidance " + formatNumber (folded, 6)
                               + " folded into its weights, so it conducts at that guidance only (got "
                               + formatNumber (g, 6) + "; the many-step model it was distilled from takes any guidance)"
                         : "generate: this model was not trained with condition dropout, so guidance "
                           "must be 1 (got "
                               + formatNumber (g, 6) + ")");
    return 1.0f; // sampled unguided: the guidance it has, if any, is in its weights
}

float conductedGuidance (const Request& request, const DiffusionModelConfig& config)
{
    const float sampled = resolvedGuidance (request, config);
    return config.distilled && ! config.guidanceTrained ? config.distilled->guidance : sampled;
}

int resolvedSteps (const Request& request, const DiffusionModelConfig& config)
{
    return request.steps.value_or (config.distilled ? int (config.distilled->timesteps.size()) : defaultSteps);
}

namespace
{
void validateBeats (const BeatGrid& beats)
{
    for (std::size_t i = 0; i < beats.seconds.size(); ++i)
        check (std::isfinite (beats.seconds[i]) && (i == 0 || beats.seconds[i] > beats.seconds[i - 1]),
               "generate: the given beats must be finite and in ascending order (beat " + std::to_string (i + 1)
                   + " at " + formatNumber (beats.seconds[i], 3) + " s)");
}
} // namespace

void validateExcerpt (const Request& r)
{
    check (std::isfinite (r.start) && r.start >= 0.0 && std::isfinite (r.duration) && r.duration >= 0.0,
           "generate: the excerpt's start and duration must be >= 0 s, got " + formatNumber (r.start) + " and "
               + formatNumber (r.duration));
}

float validateRequest (const Request& r, const DiffusionModelConfig& config)
{
    const int T = config.diffusionSteps, steps = resolvedSteps (r, config);
    check (steps >= 1 && steps <= T,
           "generate: steps must be in 1.." + std::to_string (T) + ", got " + std::to_string (steps));
    const float g = resolvedGuidance (r, config);
    check (std::isfinite (g) && g >= 0.0f && g <= 20.0f,
           "generate: guidance must be in [0, 20], got " + formatNumber (g, 6));
    check (r.guidanceLow >= 0.0f && r.guidanceLow <= r.guidanceHigh && r.guidanceHigh <= 1.0f,
           "generate: the guidance interval must lie in [0, 1] with low <= high, got ["
               + formatNumber (r.guidanceLow, 6) + ", " + formatNumber (r.guidanceHigh, 6) + "]");
    check (config.guidanceTrained || (r.guidanceLow == 0.0f && r.guidanceHigh == 1.0f),
           "generate: a guidance interval needs a model trained for guidance; this one "
               + std::string (config.distilled ? "has its guidance in its weights" : "samples without guidance")
               + " (got [" + formatNumber (r.guidanceLow, 6) + ", " + formatNumber (r.guidanceHigh, 6) + "])");
    checkGuidedKeypoints (r.alwaysGuided, "generate");
    check (config.guidanceTrained || r.alwaysGuided.empty(),
           "generate: always-guided keypoints need a model trained for guidance; this one "
               + std::string (config.distilled ? "has its guidance in its weights" : "samples without guidance"));
    check (r.alwaysGuided.empty() || (g != 1.0f && (r.guidanceLow != 0.0f || r.guidanceHigh != 1.0f)),
           "generate: always-guided keypoints change nothing "
               + std::string (g == 1.0f ? "with guidance 1" : "when every step is guided (no limited interval)"));
    check (std::isfinite (r.eta) && r.eta >= 0.0f && r.eta <= 1.0f,
           "generate: eta must be in [0, 1], got " + formatNumber (r.eta, 6));
    const int longest = r.faithfulPositions ? config.denoiser.numFrames : config.maxWindow();
    check (r.windowFrames >= 0 && r.windowFrames <= longest,
           "generate: window of " + std::to_string (r.windowFrames) + " frames is longer than the model's "
               + (r.faithfulPositions ? "position table" : "trained window") + " of " + std::to_string (longest));
    check (r.overlapFrames >= 0, "generate: overlap must be >= 0 frames, got " + std::to_string (r.overlapFrames));
    check (r.untilFrame >= 0, "generate: untilFrame must be >= 0, got " + std::to_string (r.untilFrame));
    validateExcerpt (r);
    validateBeats (r.beats);
    return g;
}

LongFormOptions longFormOptions (const Request& r, const DiffusionModelConfig& config)
{
    const float guidance = validateRequest (r, config);
    LongFormOptions o;
    o.sample.steps = resolvedSteps (r, config);
    o.sample.spacing = r.trailing ? Spacing::trailing : Spacing::evenly;
    if (config.distilled && o.sample.steps == int (config.distilled->timesteps.size()))
        o.sample.timesteps = config.distilled->timesteps; // the schedule it was distilled for, not a respaced one
    o.sample.eta = r.eta;
    o.sample.guidance = guidance;
    o.sample.guidanceLow = r.guidanceLow;
    o.sample.guidanceHigh = r.guidanceHigh;
    o.sample.alwaysGuided = r.alwaysGuided;
    o.holdFraming = r.holdFraming;
    for (float m : config.motionMean)
        o.sample.imageOffset.push_back (float (m / config.motionScale));
    o.window =
        r.windowFrames > 0 ? r.windowFrames : (r.faithfulPositions ? config.denoiser.numFrames : config.maxWindow());
    o.overlap = r.overlapFrames;
    o.frames = r.untilFrame;
    o.seed = r.seed;
    return o;
}

BeatGrid beatsForExcerpt (const Request& r, double start, double seconds, const DiffusionModelConfig& config)
{
    if (r.beats.seconds.empty())
        return {};
    check (config.beatPhase,
           "generate: this model does not follow beats, so the given beats would change nothing (a model "
           "trained with --beat-phase or --bar-phase, as the bundled one, follows them)");
    validateBeats (r.beats);
    auto beats = shiftedBeats (r.beats, -start, -1.0);
    check (beats.seconds.size() >= 2, "generate: fewer than two of the given beats lie after the excerpt's start ("
                                          + formatNumber (start) + " s): " + std::to_string (beats.seconds.size()));
    const auto near = std::count_if (beats.seconds.begin(), beats.seconds.end(), // a slow beat's neighbours count
                                     [seconds] (double t) { return t < seconds + 2.0; });
    check (near >= 2, "generate: fewer than two of the given beats lie in or beside the music conducted ("
                          + formatNumber (start) + " to " + formatNumber (start + seconds, 3)
                          + " s): " + std::to_string (near) + "; the first given is at "
                          + formatNumber (r.beats.seconds.front(), 3) + " s");
    return beats;
}

} // namespace ictus
