#include "metrics/BeatPhase.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>

namespace ictus
{
namespace
{
/** The phase in the beat at time t and the beat period there, from beats (>= 2, ascending). */
std::pair<double, double> phaseAt (const std::vector<double>& beats, double t)
{
    const auto next = std::upper_bound (beats.begin(), beats.end(), t);
    const auto i = std::clamp<std::ptrdiff_t> (next - beats.begin() - 1, 0, std::ptrdiff_t (beats.size()) - 2);
    const double from = beats[std::size_t (i)], period = beats[std::size_t (i) + 1] - from;
    const double beatsSince = (t - from) / period; // negative before the first beat, > 1 after the last
    return { beatsSince - std::floor (beatsSince), period };
}
} // namespace

std::vector<float> beatPhaseFeatures (const std::vector<double>& beatSeconds, int frames, double fps)
{
    std::vector<float> out (std::size_t (std::max (0, frames)) * beatPhaseWidth, 0.0f);
    if (beatSeconds.size() < 2)
        return out;
    constexpr double twoPi = 6.283185307179586;
    for (int f = 0; f < frames; ++f)
    {
        const auto [phase, period] = phaseAt (beatSeconds, f / fps);
        auto* row = out.data() + std::size_t (f) * beatPhaseWidth;
        row[0] = float (std::sin (twoPi * phase));
        row[1] = float (std::cos (twoPi * phase));
        row[2] = float (std::log2 (60.0 / std::max (period, 1e-3) / 120.0));
    }
    return out;
}

BeatTrackerOptions conditionTracker()
{
    BeatTrackerOptions o; // chosen on the synthetic val split: true beats found with F 0.64 (0.56 with the metric's 100 / 120 BPM)
    o.tightness = 30.0;
    o.startBpm = 80.0;
    return o;
}

std::vector<float> beatPhaseFeatures (const float* mel, int frames)
{
    const auto beats = beatTrack (onsetStrength (mel, frames, layout::melBins), conditionTracker());
    return beatPhaseFeatures (beats.seconds, (frames + 2) / 3, layout::motionFps);
}

std::vector<float> beatPhaseFeatures (const MelFrames& mel)
{
    check (mel.values.size() == std::size_t (mel.frames) * layout::melBins, "beat phase: the mel holds "
               + std::to_string (mel.values.size()) + " values, expected frames x 128");
    return beatPhaseFeatures (mel.values.data(), mel.frames);
}

} // namespace ictus
