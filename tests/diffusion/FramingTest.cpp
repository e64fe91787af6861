// One camera across windows (diffusion/Framing.h): the torso's size in the picture, and x0 scaled to a size.
#include "ictus/Error.h"
#include "data/Skeleton.h"
#include "diffusion/Framing.h"

#include <gtest/gtest.h>

using namespace ictus;

namespace
{
/** A body of random joints (B, T, 26) near the middle of the picture. */
torch::Tensor randomMotion (int64_t batch, int64_t frames)
{
    torch::manual_seed (5);
    return 0.5 + 0.1 * torch::randn ({ batch, frames, skeleton::numJoints * 2 });
}

/** The torso's centre over frames (B, 2) of motion already in the picture. */
torch::Tensor torsoCentre (const torch::Tensor& m)
{
    using namespace skeleton;
    auto j = m.view ({ m.size (0), m.size (1), numJoints, 2 });
    return j.index_select (2, torch::tensor ({ leftShoulder, rightShoulder, leftHip, rightHip }, torch::kInt64))
        .mean ({ 1, 2 });
}
} // namespace

TEST (Framing, TorsoSizeIsTheRootMeanSquareWidthAndHeightOfShouldersAndHipsAboutTheirCentre)
{
    // shoulders at (+-0.1, -0.26), hips at (+-0.06, 0) about any centre: the width and height are their rms x and y
    // distances from (0, -0.13)
    auto m = torch::zeros ({ 1, 3, 26 });
    const std::vector<std::pair<int, std::pair<float, float>>> at { { skeleton::leftShoulder, { 0.6f, 0.49f } },
                                                                    { skeleton::rightShoulder, { 0.4f, 0.49f } },
                                                                    { skeleton::leftHip, { 0.56f, 0.75f } },
                                                                    { skeleton::rightHip, { 0.44f, 0.75f } } };
    for (const auto& [joint, xy] : at)
    {
        m.select (2, joint * 2).fill_ (xy.first);
        m.select (2, joint * 2 + 1).fill_ (xy.second);
    }
    const auto expected =
        torch::tensor ({ { std::sqrt ((2 * 0.1 * 0.1 + 2 * 0.06 * 0.06) / 4), 0.13 } }, torch::kFloat32);
    EXPECT_TRUE (torch::allclose (torsoSize (m, {}), expected, 0.0, 1e-6)) << torsoSize (m, {});
    // in model space (the picture less an offset) the same body has the same size
    std::vector<float> offset (26);
    for (std::size_t i = 0; i < offset.size(); ++i)
        offset[i] = 0.3f + 0.01f * float (i);
    EXPECT_TRUE (torch::allclose (torsoSize (m - torch::tensor (offset), offset), expected, 0.0, 1e-6));
}

TEST (Framing, HoldScalesTheWholeBodyAboutItsTorsoCentreToTheGivenWidthAndHeight)
{
    std::vector<float> offset (26, 0.45f);
    const auto picture = randomMotion (2, 40);
    const auto x0 = picture - 0.45;
    const auto size = torch::tensor ({ { 0.05f, 0.08f }, { 0.2f, 0.1f } });
    const auto held = holdFraming (x0, size, offset);
    EXPECT_TRUE (torch::allclose (torsoSize (held, offset), size, 1e-5, 1e-6));
    // about the torso's centre: the centre stays, every joint's offset from it scales by one factor per sample and axis
    const auto before = torsoCentre (picture), after = torsoCentre (held + 0.45);
    EXPECT_TRUE (torch::allclose (before, after, 1e-5, 1e-6));
    for (int b = 0; b < 2; ++b)
    {
        const auto rel0 = (picture[b].view ({ 40, 13, 2 }) - before[b]),
                   rel1 = ((held[b] + 0.45).view ({ 40, 13, 2 }) - before[b]);
        const auto factor = size[b] / torsoSize (x0.narrow (0, b, 1), offset)[0];
        EXPECT_TRUE (torch::allclose (rel1, rel0 * factor, 1e-4, 1e-5)) << "sample " << b;
    }
}

TEST (Framing, RefusesASizePerSampleThatDoesNotMatch)
{
    const auto x0 = randomMotion (2, 10);
    EXPECT_THROW (holdFraming (x0, torch::ones ({ 3, 2 }), {}), Error);
    EXPECT_THROW (holdFraming (x0, torch::ones ({ 2 }), {}), Error) << "one size per sample, not a width and a height";
    EXPECT_THROW (torsoSize (x0, std::vector<float> (5, 0.0f)), Error);
}
