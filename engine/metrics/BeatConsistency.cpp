// Beat Consistency (BC), paper protocol (units mixed, bug B5) and corrected protocol (seconds, both directions).
#include "metrics/BeatConsistency.h"

#include "ictus/Error.h"

#include <cmath>
#include <limits>

namespace ictus
{

BeatScore beatAlignment (const std::vector<double>& source, const std::vector<double>& target, double sigma)
{
    check (sigma > 0.0, "beat consistency: sigma must be positive");
    BeatScore result;
    result.sourceBeats = source.size();
    result.targetBeats = target.size();
    if (source.empty())
    {
        result.score = std::numeric_limits<double>::quiet_NaN();
        return result;
    }
    result.defined = true;
    if (target.empty())
        return result; // the reference: no motion beats -> 0
    double sum = 0.0;
    for (double s : source)
    {
        double nearest = std::numeric_limits<double>::infinity();
        for (double t : target)
            nearest = std::min (nearest, std::abs (s - t));
        sum += std::exp (-nearest * nearest / (2.0 * sigma * sigma));
    }
    result.score = sum / double (source.size());
    return result;
}

BeatScore beatConsistencyPaper (const std::vector<int>& musicFrames90, const std::vector<int>& motionFrames30,
                                double sigmaFrames)
{
    return beatAlignment (std::vector<double> (musicFrames90.begin(), musicFrames90.end()),
                          std::vector<double> (motionFrames30.begin(), motionFrames30.end()), sigmaFrames);
}

BeatConsistencyBoth beatConsistencyCorrected (const std::vector<double>& musicSeconds,
                                              const std::vector<double>& motionSeconds, double sigmaSeconds)
{
    return { beatAlignment (musicSeconds, motionSeconds, sigmaSeconds),
             beatAlignment (motionSeconds, musicSeconds, sigmaSeconds) };
}

BeatScoreMean meanBeatScore (const std::vector<BeatScore>& clips)
{
    BeatScoreMean result;
    double sum = 0.0;
    for (const auto& clip : clips)
    {
        if (! clip.defined)
        {
            ++result.skipped;
            continue;
        }
        sum += clip.score;
        ++result.defined;
    }
    result.mean = result.defined ? sum / double (result.defined) : std::numeric_limits<double>::quiet_NaN();
    return result;
}

} // namespace ictus
