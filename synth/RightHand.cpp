// The right hand: classical beat patterns, each ictus a stop at the bottom followed by a rebound.
#include "synth/Gesture.h"

#include <algorithm>

namespace ictus::synth::detail
{

double warp (double tau, double sharpness, double click)
{
    const double x = std::clamp ((tau - click) / std::max (1e-6, 1.0 - click), 0.0, 1.0);
    constexpr int steps = 256;
    double done = 0, total = 0;
    for (int i = 0; i < steps; ++i)
    {
        const double w = std::pow (std::sin (3.141592653589793 * (i + 0.5) / steps), sharpness);
        total += w;
        done += w * std::clamp (x * steps - i, 0.0, 1.0);
    }
    return done / total;
}

void HandPath::add (Key key)
{
    if (! path.empty() && key.time <= path.back().time + 1e-3)
        key.time = path.back().time + 1e-3;
    path.push_back (key);
}

namespace
{

V bezier (const Key& a, const Key& b, double u)
{
    const V p1 = a.pos + a.out, p2 = b.pos + b.in;
    const double v = 1 - u;
    return a.pos * (v * v * v) + p1 * (3 * v * v * u) + p2 * (3 * v * u * u) + b.pos * (u * u * u);
}

/** The Bezier parameter at a fraction of the move's arc length (so the speed follows the warp exactly). */
double parameterAtArc (const Key& a, const Key& b, double fraction)
{
    constexpr int steps = 48;
    double cumulative[steps + 1] = { 0 };
    V previous = a.pos;
    for (int i = 1; i <= steps; ++i)
    {
        const V p = bezier (a, b, i / double (steps));
        cumulative[i] = cumulative[i - 1] + (p - previous).length();
        previous = p;
    }
    if (cumulative[steps] < 1e-9)
        return fraction;
    const double target = fraction * cumulative[steps];
    const int i = int (std::lower_bound (cumulative + 1, cumulative + steps, target) - cumulative);
    const double span = std::max (1e-12, cumulative[i] - cumulative[i - 1]);
    return (i - 1 + std::clamp ((target - cumulative[i - 1]) / span, 0.0, 1.0)) / steps;
}

} // namespace

V HandPath::at (double time) const
{
    if (path.empty())
        return {};
    if (time <= path.front().time)
        return path.front().pos;
    if (time >= path.back().time)
        return path.back().pos;
    const auto next =
        std::upper_bound (path.begin(), path.end(), time, [] (double t, const Key& k) { return t < k.time; });
    const Key& a = *(next - 1);
    const Key& b = *next;
    const double fraction = warp ((time - a.time) / (b.time - a.time), a.sharpness, a.click);
    return bezier (a, b, parameterAtArc (a, b, fraction));
}

Body restBody (const ConductorStyle& style)
{
    Body body;
    const V shoulderCentre = body.hipCentre + V { 0, -style.torso };
    body.rightShoulder = shoulderCentre + V { -0.1, 0 };
    body.leftShoulder = shoulderCentre + V { 0.1, 0 };
    return body;
}

namespace
{

/** Ictus points of the classical patterns, seen from the front (the conductor's right = smaller x). */
V patternPoint (int index, int beats)
{
    static const std::vector<V> two { { 0, 0.5 }, { -0.15, 0.32 } };
    static const std::vector<V> three { { 0, 0.5 }, { -0.5, 0.35 }, { -0.12, 0.25 } };
    static const std::vector<V> four { { 0, 0.5 }, { 0.38, 0.4 }, { -0.5, 0.38 }, { -0.12, 0.25 } };
    static const std::vector<V> six { { 0, 0.5 },    { 0.12, 0.46 },  { 0.26, 0.42 },
                                      { -0.5, 0.4 }, { -0.38, 0.34 }, { -0.12, 0.25 } };
    const auto& p = beats == 2 ? two : beats == 3 ? three : beats == 6 ? six : four;
    return p[std::size_t (std::clamp (index, 0, int (p.size()) - 1))];
}

class RightHandBuilder
{
public:
    RightHandBuilder (const Score& s, const ConductorStyle& st, const Body& b, Random& r)
        : score (s), style (st), body (b), rng (r)
    {
        centre = body.rightShoulder + V { -0.02 + style.centreX, 0.165 + style.height };
    }

    HandPath build()
    {
        const auto& beats = score.beats;
        for (std::size_t i = 0; i < beats.size(); ++i)
        {
            if (! conducted (i))
                continue;
            if (isPrep (i))
                addReady (i);
            addBeat (i);
            if (beats[i].last)
                addCutOff (i);
        }
        return path;
    }

private:
    const Score& score;
    const ConductorStyle& style;
    const Body& body;
    Random& rng;
    V centre;
    HandPath path;

    bool isPrep (std::size_t i) const
    {
        return ! score.beats[i].sounding && i + 1 < score.beats.size() && score.beats[i + 1].entry;
    }
    bool conducted (std::size_t i) const { return score.beats[i].sounding || isPrep (i); }

    double sizeFor (const Beat& b) const { return style.size * (1.0 - style.dynamicRange * (1.0 - b.dynamic)); }

    V ictus (const Beat& b) const
    {
        const V p = patternPoint (b.index, b.beatsPerBar);
        return centre + V { p.x * style.width, p.y } * sizeFor (b);
    }

    double motionTime (double t) { return t - style.lead + rng.normal (0, style.timingJitter); }

    const Beat* nextConducted (std::size_t i) const
    {
        for (std::size_t j = i + 1; j < score.beats.size(); ++j)
            if (conducted (j))
                return &score.beats[j];
        return nullptr;
    }

    void addBeat (std::size_t i)
    {
        const Beat& b = score.beats[i];
        const double s = sizeFor (b);
        const bool prep = isPrep (i);
        Key k;
        k.time = motionTime (b.time);
        k.pos = ictus (b);
        k.in = { 0, -(b.index == 0 ? 2.2 : 1.55) * s }; // strokes fall onto the ictus from well above
        const Beat* next = nextConducted (i);
        const bool toDownbeat = next == nullptr || next->index == 0;
        const double lateral = next != nullptr ? (ictus (*next).x - k.pos.x) : 0.0;
        k.out = { 0.3 * lateral, -1.7 * style.rebound * s * (toDownbeat ? 1.5 : 1.0) * (prep ? 1.2 : 1.0) };
        const double smooth = std::clamp (0.5 * style.smoothness + 0.5 * b.legato, 0.0, 1.0);
        k.sharpness = 2.2 - 1.7 * smooth;
        k.click = style.click * (1.0 - b.legato);
        path.add (k);
    }

    /** Still in the ready position, then into the preparatory beat's point. */
    void addReady (std::size_t i)
    {
        const Beat& b = score.beats[i];
        Key k;
        k.pos = ictus (b) + V { 0.01, 0.04 };
        k.time = b.time - style.lead - std::max (0.5, 0.8 * b.duration);
        if (! path.keys().empty())
            k.time = std::max (k.time, path.keys().back().time + 0.1);
        path.add (k);
    }

    /** A cut-off (or, on a fermata, a sustained hold then the cut-off); the release at the very end. */
    void addCutOff (std::size_t i)
    {
        const Beat& b = score.beats[i];
        const double s = sizeFor (b);
        const V p = ictus (b);
        const double end = b.time + b.duration - style.lead;
        if (b.fermata)
        {
            Key hold;
            hold.pos = p + V { -0.05 * s, -0.45 * s };
            hold.time = std::max (b.time - style.lead + 0.25, end - 0.35);
            path.add (hold);
        }
        Key cut;
        cut.pos = p + V { -0.12 * s, -0.2 * s };
        cut.in = { 0.15 * s, -0.25 * s };
        cut.time = end;
        cut.sharpness = 1.0;
        path.add (cut);
        if (nextConducted (i) == nullptr)
        {
            Key rest;
            rest.pos = body.rightShoulder + V { 0.03, 0.25 };
            rest.time = end + rng.uniform (0.8, 1.6);
            path.add (rest);
        }
    }
};

} // namespace

HandPath rightHandPath (const Score& score, const ConductorStyle& style, const Body& body, Random& rng)
{
    return RightHandBuilder (score, style, body, rng).build();
}

} // namespace ictus::synth::detail
