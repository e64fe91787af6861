#include "beats/BeatPhase.h"

#include "ictus/Error.h"

#include <algorithm>
#include <cmath>

namespace ictus
{
namespace
{
constexpr double twoPi = 6.283185307179586;

/** Where time t is among beats (>= 2, ascending): the beat before it (clamped to the first and the one before
    the last), the beats since that beat (negative before the first beat, > 1 after the last), the period there. */
struct BeatPosition
{
    std::size_t beat;
    double beatsSince, period;
};

BeatPosition positionAt (const std::vector<double>& beats, double t)
{
    const auto next = std::upper_bound (beats.begin(), beats.end(), t);
    const auto i =
        std::size_t (std::clamp<std::ptrdiff_t> (next - beats.begin() - 1, 0, std::ptrdiff_t (beats.size()) - 2));
    const double period = beats[i + 1] - beats[i];
    return { i, (t - beats[i]) / period, period };
}

/** The one-hot slot of a bar of this many conducted beats: 2, 3, 4, 6 (1 as 2, 5 as 4, 7 or more as 6). */
int meterSlot (int beatsPerBar)
{
    return beatsPerBar <= 2 ? 0 : beatsPerBar == 3 ? 1 : beatsPerBar <= 5 ? 2 : 3;
}
} // namespace

std::vector<float> beatPhaseFeatures (const std::vector<double>& beatSeconds, int frames, double fps)
{
    std::vector<float> out (std::size_t (std::max (0, frames)) * beatPhaseWidth, 0.0f);
    if (beatSeconds.size() < 2)
        return out;
    for (int f = 0; f < frames; ++f)
    {
        const auto p = positionAt (beatSeconds, f / fps);
        const double phase = p.beatsSince - std::floor (p.beatsSince), period = p.period;
        auto* row = out.data() + std::size_t (f) * beatPhaseWidth;
        row[0] = float (std::sin (twoPi * phase));
        row[1] = float (std::cos (twoPi * phase));
        row[2] = float (std::log2 (60.0 / std::max (period, 1e-3) / 120.0));
    }
    return out;
}

std::vector<float> barPhaseFeatures (const BeatGrid& grid, int frames, double fps)
{
    std::vector<float> out (std::size_t (std::max (0, frames)) * barPhaseWidth, 0.0f);
    if (grid.seconds.size() < 2 || ! grid.hasBars())
        return out;
    for (int f = 0; f < frames; ++f)
    {
        const auto p = positionAt (grid.seconds, f / fps);
        const int beats = std::max (1, grid.beatsPerBar[p.beat]);
        const double inBar = (grid.indexInBar[p.beat] + p.beatsSince) / beats;
        auto* row = out.data() + std::size_t (f) * barPhaseWidth;
        row[0] = float (std::sin (twoPi * inBar));
        row[1] = float (std::cos (twoPi * inBar));
        row[2 + meterSlot (beats)] = 1.0f;
    }
    return out;
}

BeatTrackerOptions conditionTracker()
{
    BeatTrackerOptions
        o; // chosen on the synthetic val split: true beats found with F 0.64 (0.56 with the metric's 100 / 120 BPM)
    o.tightness = 30.0;
    o.startBpm = 80.0;
    return o;
}

std::vector<double> conditionBeats (const float* mel, int frames)
{
    return beatTrack (onsetStrength (mel, frames, layout::melBins), conditionTracker()).seconds;
}

std::vector<float> beatPhaseFeatures (const float* mel, int frames)
{
    return beatPhaseFeatures (conditionBeats (mel, frames), (frames + 2) / 3, layout::motionFps);
}

std::vector<float> beatPhaseFeatures (const MelFrames& mel)
{
    check (mel.values.size() == std::size_t (mel.frames) * layout::melBins,
           "beat phase: the mel holds " + std::to_string (mel.values.size()) + " values, expected frames x 128");
    return beatPhaseFeatures (mel.values.data(), mel.frames);
}

} // namespace ictus
