#pragma once

#include "synth/Conductor.h"
#include "synth/Random.h"

#include <array>
#include <cmath>
#include <utility>
#include <vector>

/** Internals of the procedural conductor: 2D vectors, the right hand's beat path, the left hand's targets. */
namespace ictus::synth::detail
{

/** A 2D point or vector in normalized image coordinates (y down). */
struct V
{
    double x = 0, y = 0;
    V operator+ (V o) const { return { x + o.x, y + o.y }; }
    V operator- (V o) const { return { x - o.x, y - o.y }; }
    V operator* (double s) const { return { x * s, y * s }; }
    double length() const { return std::hypot (x, y); }
};

/** A key of a hand path: where the hand is at a time, the Bezier handles around it and the shape of the next move. */
struct Key
{
    double time = 0;
    V pos, in, out;         ///< handles: the curve arrives from pos + in and leaves towards pos + out
    double sharpness = 1.0; ///< exponent of the speed profile of the move that leaves this key
    double click = 0.0;     ///< fraction of the move spent still at this key first
};

/** A hand trajectory through keys: cubic Bezier moves whose speed falls to zero at every key. */
class HandPath
{
public:
    /** Adds a key (times must not decrease; equal times are nudged). */
    void add (Key key);

    /** The position at a time (held before the first and after the last key). */
    V at (double time) const;

    /** The keys. */
    const std::vector<Key>& keys() const { return path; }

private:
    std::vector<Key> path;
};

/** The body's fixed landmarks for one conductor before animation (normalized units). */
struct Body
{
    V hipCentre { 0.5, 0.75 };
    V rightShoulder, leftShoulder;
};

/** The body at rest for a style. */
Body restBody (const ConductorStyle& style);

/** The right hand's path: beat patterns, preparatory beat, fermatas, cut-offs, release. Times are motion times. */
HandPath rightHandPath (const Score& score, const ConductorStyle& style, const Body& body, Random& rng);

/** The left hand's wrist over frames (frames at 30 fps), given the right wrist per frame. */
std::vector<V> leftHandTrack (const Score& score, const ConductorStyle& style, const Body& body,
                              const std::vector<V>& rightWrist, Random& rng);

/** A smooth random signal of unit standard deviation: a sum of sinusoids with frequencies drawn in [loHz, hiHz]. */
class SlowNoise
{
public:
    SlowNoise (Random& rng, double loHz, double hiHz)
    {
        for (auto& p : parts)
            p = { 6.283185307179586 * rng.uniform (loHz, hiHz), rng.uniform (0.0, 6.283185307179586) };
    }

    /** The value at a time in seconds. */
    double at (double t) const
    {
        double sum = 0;
        for (const auto& p : parts)
            sum += std::sin (p.first * t + p.second);
        return sum * std::sqrt (2.0 / double (parts.size()));
    }

private:
    std::array<std::pair<double, double>, 3> parts {};
};

/** The whole conductor posed around the two hands' paths, in picture units before normalization and framing. */
Motion poseConductor (const Score& score, const ConductorStyle& style, Random& rng);

/** The speed profile's progress u(tau) in [0, 1]: still for `click`, then sin^sharpness speed. */
double warp (double tau, double sharpness, double click);

} // namespace ictus::synth::detail
