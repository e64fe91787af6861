#include "ProceduralGenerator.h"

#include <algorithm>
#include <cmath>

namespace ictus
{

const float* ProceduralGenerator::restPose()
{
    static const float pose[layout::joints * 2] = { 0.506f, 0.409f, 0.522f, 0.392f, 0.490f, 0.392f, 0.540f,
                                                    0.402f, 0.472f, 0.402f, 0.601f, 0.480f, 0.399f, 0.480f,
                                                    0.650f, 0.600f, 0.350f, 0.600f, 0.640f, 0.520f, 0.360f,
                                                    0.520f, 0.563f, 0.750f, 0.437f, 0.750f };
    return pose;
}

ModelInfo ProceduralGenerator::info() const
{
    return { "procedural (no model)", {}, {} };
}

static float frameRms (const std::vector<float>& samples, int frameInChunk)
{
    const auto first = std::size_t (frameInChunk) * samplesPerMotionFrame;
    double sum = 0.0;
    int count = 0;
    for (auto i = first; i < first + samplesPerMotionFrame && i < samples.size(); ++i, ++count)
        sum += double (samples[i]) * samples[i];
    return count > 0 ? float (std::sqrt (sum / count)) : 0.0f;
}

Motion ProceduralGenerator::extend (const Motion& sofar, const AudioSpan& audio, int targetFrames,
                                    const GenerationSettings& settings, const std::function<void (float)>& progress,
                                    const std::atomic<bool>& cancel)
{
    Motion m = sofar;
    const float* rest = restPose();
    const int first = m.frames;
    m.xy.reserve (std::size_t (std::max (targetFrames, first)) * layout::joints * 2);
    const auto samples = audio.read (std::int64_t (first) * samplesPerMotionFrame,
                                     std::int64_t (std::max (0, targetFrames - first)) * samplesPerMotionFrame);
    for (int f = first; f < targetFrames && ! cancel.load(); ++f)
    {
        const float amp = std::min (0.12f, 0.02f + 0.5f * frameRms (samples, f - first));
        const float phase = float (f + settings.seed) * 2.0f * 3.14159265f / 15.0f; // a 2 Hz beat pattern
        m.xy.insert (m.xy.end(), rest, rest + layout::joints * 2);
        float* joint = m.xy.data() + std::size_t (f) * layout::joints * 2;
        for (int side = 0; side < 2; ++side)
        {
            const float dir = side == 0 ? 1.0f : -1.0f;
            joint[(9 + side) * 2] += dir * amp * 0.5f * std::cos (phase);
            joint[(9 + side) * 2 + 1] += amp * std::sin (phase) - amp;
            joint[(7 + side) * 2 + 1] += 0.4f * (amp * std::sin (phase) - amp);
        }
        m.frames = f + 1;
        if (progress && (f - first) % 30 == 0)
            progress (float (f - first) / float (std::max (1, targetFrames - first)));
    }
    return m;
}

} // namespace ictus
