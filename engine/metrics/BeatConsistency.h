#pragma once

#include <cstddef>
#include <vector>

namespace ictus
{

/** One clip's beat-alignment score and whether it is defined (a score needs at least one source beat). */
struct BeatScore
{
    double score = 0.0;   ///< mean over source beats of exp(-d^2 / (2 sigma^2)); NaN when not defined
    bool defined = false; ///< false when there are no source beats (the reference code divides by zero there)
    std::size_t sourceBeats = 0;
    std::size_t targetBeats = 0;
};

/** Mean over source beats s of exp(-min_t (s - t)^2 / (2 sigma^2)); 0 when there are no target beats and
    undefined (NaN, defined = false) when there are no source beats. Units are whatever both lists share. */
BeatScore beatAlignment (const std::vector<double>& source, const std::vector<double>& target, double sigma);

/** Paper BC (spec §7, bug B5): 90 Hz music-beat indices against 30 Hz motion-beat indices, compared unconverted,
    sigma 3 "frames". 0 without motion beats; undefined without music beats. */
BeatScore beatConsistencyPaper (const std::vector<int>& musicFrames90, const std::vector<int>& motionFrames30,
                                double sigmaFrames = 3.0);

/** Corrected BC, both directions, in seconds, sigma 0.1 s (= 3 motion frames at 30 fps). */
struct BeatConsistencyBoth
{
    BeatScore musicToMotion; ///< for each music beat, the nearest motion beat (the paper's direction)
    BeatScore motionToMusic; ///< for each motion beat, the nearest music beat
};

/** Corrected BC in seconds, both directions. */
BeatConsistencyBoth beatConsistencyCorrected (const std::vector<double>& musicSeconds,
                                              const std::vector<double>& motionSeconds, double sigmaSeconds = 0.1);

/** Mean of the defined scores and how many clips were defined (undefined clips are left out, not counted as 0). */
struct BeatScoreMean
{
    double mean = 0.0;       ///< NaN when no clip is defined
    std::size_t defined = 0; ///< clips that entered the mean
    std::size_t skipped = 0; ///< clips without source beats
};

/** The average over clips of the defined scores. */
BeatScoreMean meanBeatScore (const std::vector<BeatScore>& clips);

} // namespace ictus
