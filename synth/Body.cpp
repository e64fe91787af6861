// The conductor's whole body around the two hands: weight shifts, the dip into each ictus, torso sway and lean,
// shoulders that rise with the arms, a head that nods, turns and tilts (a small 3D head, seen from the front),
// arms by two-bone IK. Units are the normalized picture's before the camera framing (y down).
#include "synth/Gesture.h"

#include "data/Skeleton.h"

#include <algorithm>

namespace ictus::synth::detail
{

namespace
{

V rotate (V v, double angle)
{
    return { v.x * std::cos (angle) - v.y * std::sin (angle), v.x * std::sin (angle) + v.y * std::cos (angle) };
}

/** The dynamic level (0..1) at a time, linear between the score's per-beat points. */
double dynamicAt (const Score& score, double t)
{
    const auto& d = score.dynamics;
    if (d.empty())
        return 0.5;
    const auto next =
        std::upper_bound (d.begin(), d.end(), t, [] (double x, const CurvePoint& p) { return x < p.time; });
    if (next == d.begin())
        return next->value;
    if (next == d.end())
        return d.back().value;
    const CurvePoint& a = *(next - 1);
    const double u = std::clamp ((t - a.time) / std::max (1e-6, next->time - a.time), 0.0, 1.0);
    return a.value + u * (next->value - a.value);
}

/** Sum of bumps exp(-((t - tb) / width)^2) at the sounding beats (gesture time), weighted by strength and dynamics. */
double beatBumps (const Score& score, double t, double lead, double width, bool strongOnly)
{
    double sum = 0;
    for (const Beat& b : score.beats)
    {
        const double d = t - (b.time - lead);
        if (! b.sounding || std::abs (d) > 4 * width)
            continue;
        const bool down = b.index == 0, middle = b.index * 2 == b.beatsPerBar;
        if (strongOnly && ! down && ! middle)
            continue;
        const double strength = down ? 1.0 : middle ? 0.6 : 0.35;
        sum += strength * (0.4 + 0.6 * b.dynamic) * std::exp (-(d / width) * (d / width));
    }
    return sum;
}

/** A point of the head in its own frame (x to the picture's right, y down, z towards the camera). */
struct Point3
{
    double x, y, z;
};

/** The face keypoints about the head's pivot in the neck, behind them (ConductorMotion100's mean face, facing the
    camera). The face is kept flat, so that turning and nodding move it more than they foreshorten its bones. */
constexpr std::array<Point3, 5> face {
    { { 0.0, 0.028, 0.07 }, { 0.02, 0.004, 0.07 }, { -0.02, 0.004, 0.07 }, { 0.051, 0.0, 0.07 }, { -0.051, 0.0, 0.07 } }
};

/** A face point turned by yaw (positive: towards the picture's right) and pitched by pitch (positive: nodding down)
    about the pivot behind the face, as the camera sees it to first order (the face moves, its shape stays), then rolled
    in the picture; returns its offset in the picture. */
V facePoint (const Point3& p, double yaw, double pitch, double roll, double size)
{
    return rotate ({ (p.x + p.z * std::sin (yaw)) * size, (p.y + p.z * std::sin (pitch)) * size }, roll);
}

class Poser
{
public:
    Poser (const Score& sc, const ConductorStyle& st, Random& r)
        : score (sc), style (st), rng (r), body (restBody (st)), sway (rng, 0.05, 0.35), weight (rng, 0.02, 0.12),
          leanNoise (rng, 0.04, 0.25), look (rng, 0.05, 0.3), tilt (rng, 0.05, 0.4), headSize (rng.uniform (0.92, 1.08))
    {
    }

    Motion pose()
    {
        const int frames = int (std::lround (score.duration * layout::motionFps));
        const HandPath right = rightHandPath (score, style, body, rng);
        std::vector<V> rightTrack (static_cast<std::size_t> (frames));
        for (int f = 0; f < frames; ++f)
            rightTrack[std::size_t (f)] = right.at (f / double (layout::motionFps));
        const std::vector<V> leftTrack = leftHandTrack (score, style, body, rightTrack, rng);
        handCentreX = 0;
        handElevation = 0;
        slowElevation.assign (std::size_t (frames), 0.0);
        for (int f = 0; f < frames; ++f)
        {
            const V p = rightTrack[std::size_t (f)];
            handCentreX += p.x / double (std::max (1, frames));
            slowElevation[std::size_t (f)] = elevation (p, body.rightShoulder);
            handElevation += slowElevation[std::size_t (f)] / double (std::max (1, frames));
        }
        smoothBothWays (slowElevation, 1.2);
        Motion m;
        m.frames = frames;
        m.xy.resize (std::size_t (frames) * layout::joints * 2);
        for (int f = 0; f < frames; ++f)
            poseFrame (m, f, rightTrack[std::size_t (f)], leftTrack[std::size_t (f)]);
        poseArm (m, arms[0], skeleton::rightShoulder, skeleton::rightElbow, skeleton::rightWrist, -1.0);
        poseArm (m, arms[1], skeleton::leftShoulder, skeleton::leftElbow, skeleton::leftWrist, 1.0);
        return m;
    }

private:
    const Score& score;
    const ConductorStyle& style;
    Random& rng;
    Body body;
    SlowNoise sway, weight, leanNoise, look, tilt;
    double headSize = 1.0, handCentreX = 0.345; ///< the beat hand's mean x: the body follows it from there
    double handElevation = 0.5;                 ///< the beat hand's mean elevation: the body rolls about it
    std::vector<double> slowElevation; ///< the beat hand's elevation followed slowly (over phrases, not strokes)
    int currentFrame = 0;
    std::array<std::vector<V>, 2> arms; ///< where each hand is asked to be per frame (right, left), in the picture

    /** Smooths a track forwards and backwards by a first-order lag of the given seconds (no delay). */
    static void smoothBothWays (std::vector<double>& track, double seconds)
    {
        const double a = 1.0 - std::exp (-1.0 / (layout::motionFps * seconds));
        for (std::size_t i = 1; i < track.size(); ++i)
            track[i] += (track[i - 1] - track[i]) * (1.0 - a);
        for (std::size_t i = track.size(); i-- > 1;)
            track[i - 1] += (track[i] - track[i - 1]) * (1.0 - a);
    }

    void set (Motion& m, int joint, V p)
    {
        m.xy[(std::size_t (currentFrame) * layout::joints + std::size_t (joint)) * 2] = float (p.x);
        m.xy[(std::size_t (currentFrame) * layout::joints + std::size_t (joint)) * 2 + 1] = float (p.y);
    }

    /** How far a hand is raised above its low position (0 at the waist, 1 at the shoulder). */
    static double elevation (V wrist, V shoulder)
    {
        return std::clamp ((shoulder.y + 0.26 - wrist.y) / 0.26, 0.0, 1.3);
    }

    void poseFrame (Motion& m, int f, V rightWrist, V leftWrist)
    {
        using namespace skeleton;
        currentFrame = f;
        const double t = f / double (layout::motionFps);
        const double dynamic = dynamicAt (score, t);
        const double dip = style.bounce * beatBumps (score, t, style.lead, 0.09, false);
        // the hips shift slowly from foot to foot and dip with the knees; the torso sways about them and follows the
        // beat hand
        const V hip = body.hipCentre + V { style.weightShift * weight.at (t), dip };
        const double swayX =
            style.sway * sway.at (t) + 0.12 * (rightWrist.x - handCentreX) + 0.3 * style.weightShift * weight.at (t);
        // the upper body rolls as one (its bones keep their lengths): with the sway, and towards the beat hand as it
        // rises fully with the hand's height over a phrase, 0.6 with each stroke (a whole-stroke roll tilts the torso
        // 10-15 degrees on every upbeat and adds speed minima off the beat)
        const double slow = slowElevation[std::size_t (f)];
        const double reachRoll =
            style.roll * (slow - handElevation + 0.6 * (elevation (rightWrist, body.rightShoulder) - slow));
        const double angle = std::asin (std::clamp (swayX / style.torso, -0.4, 0.4)) + reachRoll;
        // leaning in: with the dynamics and the phrase; the head most, the shoulders a little (keeps the torso's
        // length)
        const double lean = style.lean * (0.7 * leanNoise.at (t) + 1.4 * (dynamic - 0.5));
        const V shoulderCentre = hip + rotate ({ 0, -style.torso }, angle) + V { 0, 0.05 * lean };
        const V rsRest = shoulderCentre + rotate ({ -0.1, 0 }, angle),
                lsRest = shoulderCentre + rotate ({ 0.1, 0 }, angle);
        // a shoulder rises a little with its hand: a little, as the bone to the hip would otherwise stretch in the
        // picture
        const double riseR = std::min (0.01, style.shrug * 0.26 * elevation (rightWrist, body.rightShoulder));
        const double riseL = std::min (0.01, style.shrug * 0.26 * elevation (leftWrist, body.leftShoulder));
        const V rs = rsRest + V { -0.15 * riseR, -riseR }, ls = lsRest + V { 0.15 * riseL, -riseL };
        set (m, rightHip, hip + rotate ({ -style.hipWidth / 2, 0 }, angle)); // the upper body rolls as one
        set (m, leftHip, hip + rotate ({ style.hipWidth / 2, 0 }, angle));
        set (m, rightShoulder, rs);
        set (m, leftShoulder, ls);
        arms[0].push_back (rightWrist + (rsRest - body.rightShoulder));
        arms[1].push_back (leftWrist + (lsRest - body.leftShoulder));
        poseHead (m, t, shoulderCentre, angle, lean, rightWrist, leftWrist);
    }

    /** The head: nods on strong beats, looks around the orchestra, turns towards the left hand's cues, leans in. */
    void poseHead (Motion& m, double t, V shoulderCentre, double angle, double lean, V rightWrist, V leftWrist)
    {
        const double nod = style.nod * beatBumps (score, t, style.lead, 0.12, true);
        const double cue = elevation (leftWrist, body.leftShoulder)
                           * std::clamp (2.5 * (leftWrist.x - body.leftShoulder.x), -0.3, 0.6);
        const double yaw = std::clamp (
            style.facing + style.headTurn * (0.8 * look.at (t) + cue) + 0.5 * (rightWrist.x - handCentreX), -0.7, 0.7);
        const double pitch = 0.12 * tilt.at (t) + 4.0 * nod + 1.5 * lean;
        const double roll = 0.8 * angle + 0.25 * (rightWrist.x - body.rightShoulder.x) + 0.04 * tilt.at (t + 17.0);
        const V pivot = shoulderCentre + rotate ({ 0, -(style.neck + 0.042) }, angle)
                        + V { 0.3 * lean * std::sin (yaw), lean + nod };
        const int joints[] = { skeleton::nose, skeleton::leftEye, skeleton::rightEye, skeleton::leftEar,
                               skeleton::rightEar };
        for (std::size_t i = 0; i < face.size(); ++i)
            set (m, joints[i], pivot + facePoint (face[i], yaw, pitch, roll, headSize));
    }

    V at (const Motion& m, int f, int joint) const { return { m.x (f, joint), m.y (f, joint) }; }

    /** An arm by two-bone IK: the hand where it is asked to be (its strokes carry the beat; moved into reach where it
        is too far), the elbow the solution nearer its home (down and a little out from the shoulder), kept on its side
       between frames unless the other is clearly nearer. */
    void poseArm (Motion& m, const std::vector<V>& hands, int shoulderJoint, int elbowJoint, int wristJoint,
                  double outward)
    {
        V previous;
        for (int f = 0; f < m.frames; ++f)
        {
            currentFrame = f;
            const V shoulder = at (m, f, shoulderJoint);
            V hand = hands[std::size_t (f)];
            const double upper = style.upperArm, lower = style.forearm;
            V d = hand - shoulder;
            const double len = std::max (d.length(), 1e-6),
                         reach = std::clamp (len, std::abs (upper - lower) + 1e-3, upper + lower - 1e-3);
            d = d * (1.0 / len);
            hand = shoulder + d * reach;
            const double a = std::acos (
                std::clamp ((upper * upper + reach * reach - lower * lower) / (2 * upper * reach), -1.0, 1.0));
            const V e1 = shoulder + rotate (d, a) * upper, e2 = shoulder + rotate (d, -a) * upper;
            const V home =
                shoulder + V { outward * 0.45, 0.89 } * upper; // down and a little out: where a conductor's elbow hangs
            auto cost = [&] (V e) { return (e - home).length() + (f > 0 ? 0.2 * (e - previous).length() : 0.0); };
            previous = cost (e1) < cost (e2) ? e1 : e2;
            // the bend seen at an angle (the elbow also points back or towards the camera): its offset from the line
            // shoulder-hand foreshortened, so the elbow stays nearer the body than a flat arm's would
            const V onLine = shoulder + d * ((previous - shoulder).x * d.x + (previous - shoulder).y * d.y);
            set (m, elbowJoint, onLine + (previous - onLine) * 0.75);
            set (m, wristJoint, hand);
        }
    }
};

} // namespace

Motion poseConductor (const Score& score, const ConductorStyle& style, Random& rng)
{
    return Poser (score, style, rng).pose();
}

} // namespace ictus::synth::detail
