#pragma once

#include "HostPosition.h"

#include "ictus/Types.h"

#include <vector>

namespace ictus
{

/** The host's tempo and bars over the captured timeline, so that a beat-phase model can follow the DAW's beats
    instead of finding them. Keeps only the blocks where the musical position stops following from the one before
    (a tempo, metre or bar change, a jump); writer thread only (CaptureTimeline guards it). */
class HostTempoMap
{
public:
    /** Notes the transport of a block that covers [seconds, seconds + duration) of the timeline; ignored unless
        the host gave a PPQ position and a tempo. What was noted inside that span before is replaced. */
    void add (double seconds, double duration, const HostPosition& position);

    /** The beats in [fromSeconds, toSeconds) with their places in the bar (time signature numerators as beats per
        bar, beats of 1 / denominator notes); none where the host gave no tempo. */
    BeatGrid beats (double fromSeconds, double toSeconds) const;

    /** The kept points as numbers, six a point, for the audio cache. */
    std::vector<double> serialized() const;

    /** Restores what serialized() gave; false (the map unchanged) when the numbers are not such a map. */
    bool restore (const std::vector<double>& values);

    /** How many tempo points are kept (for tests). */
    int size() const { return int (points.size()); }

    /** Forgets everything. */
    void clear() { points.clear(); }

private:
    struct Point
    {
        double seconds = 0.0, ppq = 0.0, bpm = 120.0;
        double barStartPpq = 0.0; ///< the PPQ of a downbeat, in [0, bar length)
        int numerator = 4, denominator = 4;
    };

    static constexpr std::size_t numbersPerPoint = 6;

    static bool follows (const Point& before, const Point& p);
    void addBeatsOf (const Point& p, double from, double to, BeatGrid& grid) const;

    std::vector<Point> points; // ascending seconds
};

} // namespace ictus
