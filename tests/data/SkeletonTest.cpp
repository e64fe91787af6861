#include "ictus/Error.h"
#include "data/Skeleton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace ictus;
using namespace ictus::skeleton;

namespace
{
/** A standing conductor in pixels (1920 x 1080 frame), facing the camera, with a little motion per frame. */
Motion pixelConductor (int frames)
{
    const float pose[13][2] = { { 960, 300 },  { 975, 285 },  { 945, 285 },  { 995, 295 }, { 925, 295 },
                                { 1060, 420 }, { 860, 420 },  { 1100, 560 }, { 820, 560 }, { 1120, 680 },
                                { 800, 680 },  { 1010, 700 }, { 910, 700 } };
    Motion m { frames, std::vector<float> (std::size_t (frames) * 26) };
    for (int f = 0; f < frames; ++f)
        for (int j = 0; j < 13; ++j)
        {
            m.xy[std::size_t (f * 26 + j * 2)] = pose[j][0] + 30.0f * std::sin (0.1f * f + j);
            m.xy[std::size_t (f * 26 + j * 2 + 1)] = pose[j][1] + 20.0f * std::cos (0.07f * f + j);
        }
    return m;
}

double mean (const Motion& m, int joint, int axis)
{
    double s = 0;
    for (int f = 0; f < m.frames; ++f)
        s += axis == 0 ? m.x (f, joint) : m.y (f, joint);
    return s / m.frames;
}
} // namespace

TEST (Skeleton, JointNamesFollowCocoOrder)
{
    EXPECT_STREQ (jointName (nose), "nose");
    EXPECT_STREQ (jointName (leftEye), "left_eye");
    EXPECT_STREQ (jointName (rightShoulder), "right_shoulder");
    EXPECT_STREQ (jointName (leftWrist), "left_wrist");
    EXPECT_STREQ (jointName (rightHip), "right_hip");
    EXPECT_EQ (int (rightHip), 12);
    EXPECT_THROW (jointName (13), Error);
}

TEST (Skeleton, GraphDegreesAndNormalizedAdjacencyMatchSpec)
{
    const std::array<int, 13> specDegrees { 5, 3, 3, 2, 2, 5, 5, 3, 3, 2, 2, 3, 3 }; // spec §3.2, with self loops
    EXPECT_EQ (graphDegrees(), specDegrees);
    const auto a = graphAdjacency();
    ASSERT_EQ (a.size(), 169u);
    for (int j = 0; j < 13; ++j)
    {
        double column = 0;
        for (int i = 0; i < 13; ++i)
            column += a[std::size_t (i * 13 + j)];
        EXPECT_NEAR (column, 1.0, 1e-6) << "column " << j;
        EXPECT_FLOAT_EQ (a[std::size_t (j * 13 + j)], 1.0f / float (specDegrees[std::size_t (j)]));
    }
    EXPECT_FLOAT_EQ (a[0 * 13 + 5], 1.0f / 5.0f); // nose - left shoulder ("fake neck"), divided by deg(5)
    EXPECT_FLOAT_EQ (a[9 * 13 + 7], 1.0f / 3.0f); // wrist - elbow, divided by deg(7)
    EXPECT_FLOAT_EQ (a[9 * 13 + 10], 0.0f);       // the wrists are not connected
}

TEST (Skeleton, DrawnLimbsAreTheRendererPairsWithBothJointsPresent)
{
    // VC/DC vis_img's 18 pairs (spec §8); joint 17 ("neck") and the legs 13-16 are absent from the data.
    const std::vector<JointPair> all { { 0, 1 },   { 0, 2 },   { 1, 3 },   { 2, 4 },   { 5, 6 },   { 5, 7 },
                                       { 7, 9 },   { 6, 8 },   { 8, 10 },  { 17, 11 }, { 17, 12 }, { 11, 13 },
                                       { 12, 14 }, { 13, 15 }, { 14, 16 }, { 11, 12 }, { 5, 11 },  { 6, 12 } };
    std::vector<JointPair> drawn;
    std::copy_if (all.begin(), all.end(), std::back_inserter (drawn),
                  [] (auto p) { return p.first < 13 && p.second < 13; });
    EXPECT_EQ (drawn, std::vector<JointPair> (drawnLimbs.begin(), drawnLimbs.end()));
}

TEST (Skeleton, LeftRightPairsAndMirrorTableAgree)
{
    for (int j = 0; j < 13; ++j)
        EXPECT_EQ (mirroredJoint[std::size_t (mirroredJoint[std::size_t (j)])], j);
    for (auto [l, r] : leftRightPairs)
    {
        EXPECT_EQ (mirroredJoint[std::size_t (l)], r);
        EXPECT_EQ (std::string (jointName (l)).substr (0, 5), "left_");
        EXPECT_EQ (std::string (jointName (r)).substr (0, 6), "right_");
        EXPECT_EQ (std::string (jointName (l)).substr (5), std::string (jointName (r)).substr (6));
    }
    EXPECT_EQ (mirroredJoint[nose], int (nose));
}

TEST (Skeleton, NormalizeGivesShoulderWidthPointTwoAndHipCentre)
{
    const auto raw = pixelConductor (90);
    const auto n = normalizeMotion (raw, 1920.0);
    EXPECT_NEAR (mean (n, leftShoulder, 0) - mean (n, rightShoulder, 0), normalization::shoulderWidth, 1e-6);
    EXPECT_NEAR ((mean (n, leftHip, 0) + mean (n, rightHip, 0)) / 2, normalization::hipCentreX, 1e-6);
    EXPECT_NEAR ((mean (n, leftHip, 1) + mean (n, rightHip, 1)) / 2, normalization::hipCentreY, 1e-6);
    // One scale for x and y (the aspect ratio is kept): 200 px shoulders -> 0.2, so 1 px -> 0.001.
    const double scale = 0.2 / (mean (raw, leftShoulder, 0) - mean (raw, rightShoulder, 0));
    EXPECT_NEAR (n.y (5, nose) - n.y (5, leftWrist), (raw.y (5, nose) - raw.y (5, leftWrist)) * scale, 1e-5);
    EXPECT_NEAR (n.x (5, nose) - n.x (5, leftWrist), (raw.x (5, nose) - raw.x (5, leftWrist)) * scale, 1e-5);
    // The frame width cancels out of the normalized result.
    const auto other = normalizeMotion (raw, 1280.0);
    for (std::size_t i = 0; i < n.xy.size(); ++i)
        ASSERT_NEAR (other.xy[i], n.xy[i], 1e-5);
}

TEST (Skeleton, NormalizeRejectsMirroredAndEmptyMotion)
{
    auto backToCamera = pixelConductor (10); // x flipped without swapping the labels: left shoulder at smaller x
    for (std::size_t i = 0; i < backToCamera.xy.size(); i += 2)
        backToCamera.xy[i] = 1920.0f - backToCamera.xy[i];
    EXPECT_THROW (normalizeMotion (backToCamera, 1920.0), Error);
    EXPECT_THROW (normalizeMotion (Motion {}, 1920.0), Error);
    EXPECT_THROW (normalizeMotion (Motion { 2, std::vector<float> (10) }, 1920.0), Error);
}

TEST (Skeleton, MirrorSwapsSidesKeepsHipCentreAndIsAnInvolution)
{
    const auto n = normalizeMotion (pixelConductor (30), 1920.0);
    const auto m = mirrorMotion (n);
    EXPECT_NEAR (m.x (3, leftWrist), 1.0 - n.x (3, rightWrist), 1e-6);
    EXPECT_FLOAT_EQ (m.y (3, leftWrist), n.y (3, rightWrist));
    EXPECT_NEAR (m.x (3, nose), 1.0 - n.x (3, nose), 1e-6);
    // Still facing the camera: left shoulder at larger x, same width, same hip centre.
    EXPECT_NEAR (mean (m, leftShoulder, 0) - mean (m, rightShoulder, 0), 0.2, 1e-5);
    EXPECT_NEAR ((mean (m, leftHip, 0) + mean (m, rightHip, 0)) / 2, 0.5, 1e-5);
    const auto back = mirrorMotion (m);
    for (std::size_t i = 0; i < n.xy.size(); ++i)
        ASSERT_NEAR (back.xy[i], n.xy[i], 1e-6);
}

TEST (Skeleton, BoneLengthsOfAKnownPose)
{
    Motion m { 1, std::vector<float> (26, 0.0f) };
    m.xy[leftShoulder * 2] = 3.0f;  // (3, 0)
    m.xy[leftElbow * 2 + 1] = 4.0f; // (0, 4): shoulder-elbow = 5
    const auto all = boneLengths (m);
    ASSERT_EQ (all.size(), 12u);
    EXPECT_FLOAT_EQ (all[5], 5.0f); // drawn limb 5 is (5, 7)
    EXPECT_FLOAT_EQ (all[4], 3.0f); // (5, 6): right shoulder at the origin
    const auto some = boneLengths (m, { { leftElbow, leftShoulder }, { nose, leftEye } });
    EXPECT_EQ (some, (std::vector<float> { 5.0f, 0.0f }));
    EXPECT_THROW (boneLengths (m, { { 0, 13 } }), Error);
}

TEST (Skeleton, MeanPoseAveragesFrames)
{
    Motion m { 2, std::vector<float> (52, 1.0f) };
    std::fill (m.xy.begin() + 26, m.xy.end(), 3.0f);
    EXPECT_EQ (meanPose (m), std::vector<float> (26, 2.0f));
}

TEST (Skeleton, PlausibilityCountsFramesOutsideTheImageAndStretchedLimbs)
{
    auto m = normalizeMotion (pixelConductor (10), 1920.0);
    for (int f = 1; f < m.frames; ++f) // a still pose: every limb keeps its length
        std::copy (m.xy.begin(), m.xy.begin() + 26, m.xy.begin() + f * 26);
    const auto still = plausibility (m);
    EXPECT_EQ (still.frames, 10);
    EXPECT_EQ (still.framesOutside, 0);
    EXPECT_EQ (still.framesStretched, 0);
    EXPECT_NEAR (still.maxStretch, 0.0, 1e-6);

    m.xy[(3 * 13 + 10) * 2] = 1.5f; // frame 3: the right wrist leaves the image (and stretches its forearm)
    m.xy[(7 * 13 + 0) * 2 + 1] = std::nanf (""); // frame 7: a NaN keypoint counts as outside
    const auto moved = plausibility (m);
    EXPECT_EQ (moved.framesOutside, 2);
    EXPECT_GE (moved.framesStretched, 1);
    EXPECT_GT (moved.maxStretch, 0.1);
    EXPECT_EQ (plausibility (m, moved.maxStretch + 0.01).framesStretched, 0) << "the tolerance decides";
}

TEST (Skeleton, KeepLimbLengthsGivesArmsAndFaceTheirMeanLengthAlongTheirOwnDirection)
{
    auto m = normalizeMotion (pixelConductor (20), 1920.0);
    for (int f = 0; f < m.frames; f += 3) // every third frame the right forearm is 40 % longer
        for (int axis = 0; axis < 2; ++axis)
        {
            auto& wrist = m.xy[std::size_t (f * 13 + rightWrist) * 2 + std::size_t (axis)];
            const float elbow = m.xy[std::size_t (f * 13 + rightElbow) * 2 + std::size_t (axis)];
            wrist = elbow + 1.4f * (wrist - elbow);
        }
    ASSERT_GT (plausibility (m).framesStretched, 0);
    const auto held = keepLimbLengths (m);
    const std::vector<JointPair> limbs (heldLimbs.begin(), heldLimbs.end());
    const auto before = boneLengths (m, limbs), after = boneLengths (held, limbs);
    for (std::size_t b = 0; b < limbs.size(); ++b)
    {
        double mean = 0.0;
        for (int f = 0; f < m.frames; ++f)
            mean += before[std::size_t (f) * limbs.size() + b] / m.frames;
        for (int f = 0; f < m.frames; ++f)
        {
            EXPECT_NEAR (after[std::size_t (f) * limbs.size() + b], mean, 1e-6) << "limb " << b << " frame " << f;
            const auto [p, c] = limbs[b];
            const double cross = (m.x (f, c) - m.x (f, p)) * (held.y (f, c) - held.y (f, p))
                                 - (m.y (f, c) - m.y (f, p)) * (held.x (f, c) - held.x (f, p));
            EXPECT_NEAR (cross, 0.0, 1e-6) << "the limb keeps its direction";
        }
    }
    for (int f = 0; f < m.frames; ++f)
        for (int j : { nose, leftShoulder, rightShoulder, leftHip, rightHip })
        {
            EXPECT_EQ (held.x (f, j), m.x (f, j));
            EXPECT_EQ (held.y (f, j), m.y (f, j));
        }
    EXPECT_EQ (keepLimbLengths (Motion {}).frames, 0);
}
