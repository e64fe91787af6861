#pragma once

#include "synth/Conductor.h"
#include "synth/Random.h"

#include <cmath>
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
    V pos, in, out;          ///< handles: the curve arrives from pos + in and leaves towards pos + out
    double sharpness = 1.0;  ///< exponent of the speed profile of the move that leaves this key
    double click = 0.0;      ///< fraction of the move spent still at this key first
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

/** The speed profile's progress u(tau) in [0, 1]: still for `click`, then sin^sharpness speed. */
double warp (double tau, double sharpness, double click);

} // namespace ictus::synth::detail
