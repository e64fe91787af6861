// The left hand: mirrors the right in loud tutti, rests, or gives cue and dynamic gestures (rising, palm down).
#include "synth/Gesture.h"

#include <algorithm>

namespace ictus::synth::detail
{

namespace
{

/** A run of sounding beats that share a left-hand instruction. */
struct Run
{
    double start = 0, end = 0;
    LeftHand mode = LeftHand::rest;
    V aim; ///< where this gesture points: the section cued, the side a dynamic is shaped on
};

std::vector<Run> leftRuns (const Score& score, const ConductorStyle& style, Random& rng)
{
    std::vector<Run> runs;
    for (const Beat& b : score.beats)
    {
        const double t0 = b.time - style.lead, t1 = t0 + b.duration;
        const LeftHand mode = b.sounding ? b.left : LeftHand::rest;
        if (! runs.empty() && runs.back().mode == mode && std::abs (runs.back().end - t0) < 0.5)
            runs.back().end = t1;
        else
            runs.push_back ({ t0, t1, mode, {} });
    }
    for (Run& r : runs)
    {
        if (r.mode != LeftHand::rest && ! rng.chance (r.mode == LeftHand::mirror ? 0.9 : style.leftActivity))
            r.mode = LeftHand::rest;
        r.aim = { rng.uniform (-0.2, 0.26), rng.uniform (-0.15, 0.0) };
    }
    return runs;
}

double smoothStep (double x)
{
    x = std::clamp (x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

V restTarget (const ConductorStyle& style, const Body& body)
{
    return body.leftShoulder + (style.restAtSide ? V { 0.07, 0.28 } : V { 0.005, 0.14 });
}

/** Where the left hand is asked to be at a time within a run (mirror handled separately). */
V target (const Run& run, double t, const ConductorStyle& style, const Body& body)
{
    const double f = smoothStep ((t - run.start) / std::max (0.3, run.end - run.start));
    const V shoulder = body.leftShoulder;
    switch (run.mode)
    {
        case LeftHand::crescendo:
            return shoulder + run.aim + V { 0.03, 0.17 - 0.3 * f }; // palm up, rising
        case LeftHand::diminuendo:
            return shoulder + run.aim + V { 0.02, -0.06 + 0.22 * f }; // palm down, sinking
        case LeftHand::cue:
            return shoulder + run.aim * 1.5 + V { 0.08, 0.0 }; // pointing at a section
        default:
            return restTarget (style, body)
                   + V { 0.5 * (run.aim.x - 0.04), 0.0 }; // where each rest falls varies a little
    }
}

} // namespace

std::vector<V> leftHandTrack (const Score& score, const ConductorStyle& style, const Body& body,
                              const std::vector<V>& rightWrist, Random& rng)
{
    const std::vector<Run> runs = leftRuns (score, style, rng);
    const double dt = 1.0 / 30.0, omega = 1.0 / style.leftSmoothing;
    V pos = restTarget (style, body), vel;
    double mirrorWeight = 0;
    std::size_t r = 0;
    std::vector<V> track (rightWrist.size());
    for (std::size_t f = 0; f < track.size(); ++f)
    {
        const double t = f * dt;
        while (r + 1 < runs.size() && runs[r + 1].start <= t)
            ++r;
        const bool inRun = ! runs.empty() && t >= runs[r].start && t < runs[r].end;
        const Run idle { t, t + 1, LeftHand::rest, {} };
        const Run& run = inRun ? runs[r] : idle;
        const V goal = target (run, t, style, body);
        for (int sub = 0; sub < 4; ++sub)
        {
            const double h = dt / 4;
            vel = vel + ((goal - pos) * (omega * omega) - vel * (2 * omega)) * h;
            pos = pos + vel * h;
        }
        mirrorWeight += ((run.mode == LeftHand::mirror ? 1.0 : 0.0) - mirrorWeight) * std::min (1.0, dt / 0.25);
        const V mirrored { 2 * body.hipCentre.x - rightWrist[f].x, rightWrist[f].y };
        track[f] = mirrored * mirrorWeight + pos * (1 - mirrorWeight);
    }
    return track;
}

} // namespace ictus::synth::detail
