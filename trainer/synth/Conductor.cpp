// The procedural conductor: body, torso sway, head nods, arms by two-bone IK, pose-estimation noise, normalization.
#include "synth/Conductor.h"
#include "synth/Gesture.h"

#include "data/Skeleton.h"

#include <algorithm>

namespace ictus::synth
{
using namespace detail;

ConductorStyle drawConductorStyle (uint64_t seed)
{
    Random rng (seed);
    ConductorStyle s;
    s.size = rng.uniform (0.14, 0.28);
    s.dynamicRange = rng.uniform (0.3, 0.75);
    s.centreX = rng.uniform (-0.05, 0.03);
    s.height = rng.uniform (-0.04, 0.05);
    s.rebound = rng.uniform (0.25, 0.7);
    s.smoothness = rng.uniform();
    s.click = rng.uniform (0.0, 0.15);
    s.lead = rng.uniform (0.0, 0.08);
    s.timingJitter = rng.uniform (0.0, 0.02);
    s.leftActivity = rng.uniform (0.3, 1.0);
    s.leftSmoothing = rng.uniform (0.12, 0.4);
    s.restAtSide = rng.chance (0.4);
    s.nod = rng.uniform (0.0, 0.012);
    s.sway = rng.uniform (0.0, 0.012);
    s.upperArm = 0.14 * rng.uniform (0.9, 1.1);
    s.forearm = 0.13 * rng.uniform (0.9, 1.1);
    s.torso = 0.27 * rng.uniform (0.93, 1.07);
    s.hipWidth = 0.126 * rng.uniform (0.9, 1.1);
    s.neck = 0.072 * rng.uniform (0.85, 1.15);
    s.jitter = rng.logUniform (0.0002, 0.0012);
    s.outlierRate = rng.logUniform (0.0005, 0.006);
    return s;
}

namespace
{

/** Elbow of a two-bone arm reaching for the wrist; the elbow bends outwards and down. Moves the wrist into reach. */
V solveElbow (V shoulder, V& wrist, double upper, double lower, double outward, const V* previous)
{
    V d = wrist - shoulder;
    double len = std::max (d.length(), 1e-6);
    const double reach = std::clamp (len, std::abs (upper - lower) + 1e-3, upper + lower - 1e-3);
    d = d * (1.0 / len);
    wrist = shoulder + d * reach;
    const double a = std::acos (std::clamp ((upper * upper + reach * reach - lower * lower) / (2 * upper * reach), -1.0, 1.0));
    auto rotate = [&] (double angle) { return shoulder + V { d.x * std::cos (angle) - d.y * std::sin (angle), d.x * std::sin (angle) + d.y * std::cos (angle) } * upper; };
    const V e1 = rotate (a), e2 = rotate (-a);
    auto score = [&] (V e) { return 0.6 * outward * (e.x - shoulder.x) + (e.y - shoulder.y); };
    if (previous == nullptr)
        return score (e1) > score (e2) ? e1 : e2;
    // keep the elbow on its side between frames (no flips), preferring outwards and down
    auto cost = [&] (V e) { return (e - *previous).length() - 0.02 * score (e); };
    return cost (e1) < cost (e2) ? e1 : e2;
}

/** Sum of bumps at strong beats: exp(-((t - tb) / w)^2) weighted by beat strength and dynamics. */
double beatBumps (const Score& score, double t, double lead, bool downbeatsOnly)
{
    double sum = 0;
    for (const Beat& b : score.beats)
    {
        const double d = t - (b.time - lead);
        if (! b.sounding || std::abs (d) > 0.4)
            continue;
        const bool strong = b.index == 0 || (! downbeatsOnly && b.index * 2 == b.beatsPerBar);
        if (strong)
            sum += (b.index == 0 ? 1.0 : 0.6) * (0.4 + 0.6 * b.dynamic) * std::exp (-(d / 0.12) * (d / 0.12));
    }
    return sum;
}

class Poser
{
public:
    Poser (const Score& sc, const ConductorStyle& st, Random& r) : score (sc), style (st), rng (r), body (restBody (st))
    {
        swayFreq = { rng.uniform (0.08, 0.25), rng.uniform (0.25, 0.5) };
        swayPhase = { rng.uniform (0, 6.28), rng.uniform (0, 6.28) };
    }

    Motion pose()
    {
        const int frames = int (std::lround (score.duration * layout::motionFps));
        const HandPath right = rightHandPath (score, style, body, rng);
        std::vector<V> rightTrack (static_cast<std::size_t> (frames));
        for (int f = 0; f < frames; ++f)
            rightTrack[std::size_t (f)] = right.at (f / double (layout::motionFps));
        const std::vector<V> leftTrack = leftHandTrack (score, style, body, rightTrack, rng);
        Motion m;
        m.frames = frames;
        m.xy.resize (std::size_t (frames) * layout::joints * 2);
        for (int f = 0; f < frames; ++f)
            poseFrame (m, f, rightTrack[std::size_t (f)], leftTrack[std::size_t (f)]);
        return m;
    }

private:
    const Score& score;
    const ConductorStyle& style;
    Random& rng;
    Body body;
    std::array<double, 2> swayFreq {}, swayPhase {};

    static void set (Motion& m, int f, int joint, V p)
    {
        m.xy[(std::size_t (f) * layout::joints + std::size_t (joint)) * 2] = float (p.x);
        m.xy[(std::size_t (f) * layout::joints + std::size_t (joint)) * 2 + 1] = float (p.y);
    }

    static V rotate (V v, double angle) { return { v.x * std::cos (angle) - v.y * std::sin (angle), v.x * std::sin (angle) + v.y * std::cos (angle) }; }

    void poseFrame (Motion& m, int f, V rightWrist, V leftWrist)
    {
        using namespace skeleton;
        currentFrame = f;
        const double t = f / double (layout::motionFps);
        const double sway = style.sway * (std::sin (6.283 * swayFreq[0] * t + swayPhase[0]) + 0.5 * std::sin (6.283 * swayFreq[1] * t + swayPhase[1]));
        const double lean = 0.3 * style.sway * beatBumps (score, t, style.lead, true);
        const double nod = style.nod * beatBumps (score, t, style.lead, false);
        const double angle = sway / style.torso;
        const V hip = body.hipCentre + V { 0.3 * sway, 0 };
        const V shoulderCentre = hip + rotate ({ 0, -style.torso }, angle) + V { 0, lean };
        const V rs = shoulderCentre + rotate ({ -0.1, 0 }, angle), ls = shoulderCentre + rotate ({ 0.1, 0 }, angle);
        set (m, rightHip, hip + V { -style.hipWidth / 2, 0 });
        set (m, leftHip, hip + V { style.hipWidth / 2, 0 });
        set (m, rightShoulder, rs);
        set (m, leftShoulder, ls);
        setArm (m, f, rs, rightWrist + (rs - body.rightShoulder), rightElbow, rightWrist_, -1.0);
        setArm (m, f, ls, leftWrist + (ls - body.leftShoulder), leftElbow, leftWrist_, 1.0);
        const double roll = angle + 0.3 * (rightWrist.x - body.rightShoulder.x);
        const V nose = shoulderCentre + rotate ({ 0, -style.neck }, angle) + V { 0.12 * (rightWrist.x - body.rightShoulder.x), nod };
        set (m, f, skeleton::nose, nose);
        set (m, f, leftEye, nose + rotate ({ 0.018, -0.016 }, roll));
        set (m, f, rightEye, nose + rotate ({ -0.018, -0.016 }, roll));
        set (m, f, leftEar, nose + rotate ({ 0.042, -0.004 }, roll));
        set (m, f, rightEar, nose + rotate ({ -0.042, -0.004 }, roll));
    }

    void set (Motion& m, int joint, V p) { set (m, currentFrame, joint, p); }

    void setArm (Motion& m, int f, V shoulder, V wrist, int elbowJoint, int wristJoint, double outward)
    {
        V& previous = outward < 0 ? rightElbowBefore : leftElbowBefore;
        const V elbow = solveElbow (shoulder, wrist, style.upperArm, style.forearm, outward, f > 0 ? &previous : nullptr);
        previous = elbow;
        set (m, f, elbowJoint, elbow);
        set (m, f, wristJoint, wrist);
    }

    int currentFrame = 0;
    V rightElbowBefore, leftElbowBefore;
    static constexpr int rightWrist_ = skeleton::rightWrist, leftWrist_ = skeleton::leftWrist;
};

/** Jitter on every coordinate and occasional outlier frames (a joint thrown off for 1-2 frames). */
void addPoseNoise (Motion& m, const ConductorStyle& style, Random& rng)
{
    // AR(1) jitter per coordinate (a pose estimator's error is partly smooth), stationary std = style.jitter
    constexpr double rho = 0.6;
    std::vector<double> state (std::size_t (layout::joints) * 2, 0.0);
    for (int f = 0; f < m.frames; ++f)
        for (int j = 0; j < layout::joints; ++j)
        {
            const double scale = (j >= 7 && j <= 10) ? 1.5 : j <= 4 ? 0.4 : 1.0; // face keypoints are found more precisely
            for (int c = 0; c < 2; ++c)
            {
                double& e = state[std::size_t (j * 2 + c)];
                e = rho * e + std::sqrt (1 - rho * rho) * rng.normal (0, style.jitter * scale);
                m.xy[(std::size_t (f) * layout::joints + std::size_t (j)) * 2 + std::size_t (c)] += float (e);
            }
        }
    for (int f = 0; f < m.frames; ++f)
    {
        if (! rng.chance (style.outlierRate))
            continue;
        const int joint = rng.weighted ({ 1, 0.5, 0.5, 0.5, 0.5, 1, 1, 2.5, 2.5, 4, 4, 0.5, 0.5 });
        const V jump { rng.normal (0, 0.04), rng.normal (0, 0.04) };
        const int length = rng.integer (1, 2);
        for (int g = f; g < std::min (m.frames, f + length); ++g)
        {
            m.xy[(std::size_t (g) * layout::joints + std::size_t (joint)) * 2] += float (jump.x);
            m.xy[(std::size_t (g) * layout::joints + std::size_t (joint)) * 2 + 1] += float (jump.y);
        }
    }
}

} // namespace

Motion conductScore (const Score& score, const ConductorStyle& style, uint64_t seed, bool noisy)
{
    Random rng (seed);
    Random noiseRng = rng.fork (7);
    Motion m = skeleton::normalizeMotion (Poser (score, style, rng).pose(), 1.0);
    if (noisy)
        addPoseNoise (m, style, noiseRng);
    for (float& v : m.xy)
        v = std::clamp (v, 0.0f, 1.0f);
    return m;
}

} // namespace ictus::synth
