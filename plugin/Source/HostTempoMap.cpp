#include "HostTempoMap.h"

#include <algorithm>
#include <cmath>

namespace ictus
{

/** Whether six numbers of HostTempoMap::serialized() can be a tempo point. */
static bool plausible (const double* v)
{
    const auto count = [] (double x) { return x >= 1.0 && x <= 64.0 && x == std::floor (x); }; // false for NaN
    return std::isfinite (v[0]) && v[0] >= 0.0 && std::isfinite (v[1]) && std::isfinite (v[2]) && v[2] > 0.0
           && std::isfinite (v[3]) && count (v[4]) && count (v[5]);
}

bool HostTempoMap::follows (const Point& before, const Point& p)
{
    const double expectedPpq = before.ppq + (p.seconds - before.seconds) * before.bpm / 60.0;
    return std::abs (expectedPpq - p.ppq) < 1.0e-3 && std::abs (before.bpm - p.bpm) < 1.0e-6
           && before.numerator == p.numerator && before.denominator == p.denominator
           && std::abs (before.barStartPpq - p.barStartPpq) < 1.0e-3;
}

void HostTempoMap::add (double seconds, double duration, const HostPosition& position)
{
    if (! position.hasPpq || ! position.hasBpm || position.bpm <= 0.0)
        return;
    Point p;
    p.seconds = seconds;
    p.ppq = position.ppq;
    p.bpm = position.bpm;
    if (position.hasTimeSignature)
        p.numerator = position.timeSigNumerator, p.denominator = position.timeSigDenominator;
    // Bars as the host counts them; without a bar start, counted from PPQ 0 (where hosts that omit it start them).
    // Kept as the downbeats' phase, so that the next bar's start does not count as a change.
    const double barLength = 4.0 * p.numerator / p.denominator,
                 barStart = position.hasBarStart ? position.barStartPpq : 0.0;
    p.barStartPpq = barStart - std::floor (barStart / barLength + 1.0e-9) * barLength;
    auto first = std::lower_bound (points.begin(), points.end(), seconds,
                                   [] (const Point& q, double s) { return q.seconds < s; });
    auto last = std::lower_bound (first, points.end(), seconds + duration,
                                  [] (const Point& q, double s) { return q.seconds < s; });
    first = points.erase (first, last);
    if (first != points.begin() && follows (*(first - 1), p))
        return;
    points.insert (first, p);
}

void HostTempoMap::addBeatsOf (const Point& p, double from, double to, BeatGrid& grid) const
{
    const double unit = 4.0 / p.denominator; // quarter notes per beat
    const double startPpq = p.ppq + (from - p.seconds) * p.bpm / 60.0;
    for (auto n = (long long) std::ceil ((startPpq - p.barStartPpq) / unit - 1.0e-9);; ++n)
    {
        const double beatPpq = p.barStartPpq + double (n) * unit;
        const double t = p.seconds + (beatPpq - p.ppq) * 60.0 / p.bpm;
        if (t >= to)
            return;
        if (! grid.seconds.empty() && t < grid.seconds.back() + 0.05)
            continue; // the same beat at a tempo point's edge
        const auto index = int (((n % p.numerator) + p.numerator) % p.numerator);
        grid.seconds.push_back (t);
        grid.indexInBar.push_back (index);
        grid.beatsPerBar.push_back (p.numerator);
    }
}

BeatGrid HostTempoMap::beats (double fromSeconds, double toSeconds) const
{
    BeatGrid grid;
    for (std::size_t i = 0; i < points.size(); ++i)
    {
        const double end = std::min (toSeconds, i + 1 < points.size() ? points[i + 1].seconds : toSeconds);
        const double start = std::max (fromSeconds, points[i].seconds);
        if (start < end)
            addBeatsOf (points[i], start, end, grid);
    }
    return grid;
}

std::vector<double> HostTempoMap::serialized() const
{
    std::vector<double> out;
    for (const auto& p : points)
        out.insert (out.end(),
                    { p.seconds, p.ppq, p.bpm, p.barStartPpq, double (p.numerator), double (p.denominator) });
    return out;
}

bool HostTempoMap::restore (const std::vector<double>& values)
{
    if (values.size() % numbersPerPoint != 0)
        return false;
    std::vector<Point> restored;
    for (std::size_t i = 0; i < values.size(); i += numbersPerPoint)
    {
        const auto* v = values.data() + i;
        if (! plausible (v) || (! restored.empty() && v[0] < restored.back().seconds))
            return false;
        restored.push_back ({ v[0], v[1], v[2], v[3], int (v[4]), int (v[5]) });
    }
    points = std::move (restored);
    return true;
}

} // namespace ictus
