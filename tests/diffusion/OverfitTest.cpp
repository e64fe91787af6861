// Overfitting one 10 s clip (300 frames) with a small denoiser (2 layers, width 64) must drive the x0 loss near
// zero within a few hundred Adam steps: the denoiser, the losses and the gradients fit together.
#include "diffusion/Losses.h"
#include "TestModels.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace ictus;

namespace
{
/** The mean x0 reconstruction loss over fixed t and noise (no dropout, no gradient). */
float evaluate (Denoiser& den, const GaussianDiffusion& d, const torch::Tensor& x0, const torch::Tensor& features)
{
    torch::NoGradGuard noGrad;
    auto gen = seededGenerator (99);
    auto t = torch::tensor ({ 0, 100, 300, 500, 700, 900, 999 }, torch::kInt64);
    auto batch = x0.expand ({ t.size (0), x0.size (1), 26 });
    auto xt = d.qSample (batch, t, torch::randn (batch.sizes(), gen));
    auto pred = den->forward (xt, t, den->encode (features.expand ({ t.size (0), x0.size (1), 64 })));
    return (pred - batch).pow (2).mean().item<float>();
}
} // namespace

TEST (Overfit, OneTenSecondClipReachesNearZeroX0Loss)
{
    torch::manual_seed (7);
    Denoiser den (test::smallDenoiser (300, 2, 64));
    GaussianDiffusion d;
    auto gen = seededGenerator (7);
    auto x0 = test::syntheticMotion (1, 300, gen);
    auto features = test::cheapFeaturizer() (test::syntheticMel (900).unsqueeze (0));
    TrainingStepOptions o;
    o.switches.conditionDropout = 0.0;
    torch::optim::Adam adam (den->parameters(), torch::optim::AdamOptions (2e-3));
    const float before = evaluate (den, d, x0, features);
    for (int step = 0; step < 400; ++step)
    {
        auto terms = trainingStep (den, d, x0.expand ({ 8, 300, 26 }), features.expand ({ 8, 300, 64 }), o, gen);
        adam.zero_grad();
        terms.total.backward();
        torch::nn::utils::clip_grad_norm_ (den->parameters(), 0.5);
        adam.step();
    }
    const float after = evaluate (den, d, x0, features);
    const float variance = (x0 - x0.mean ({ 1 }, true)).pow (2).mean().item<float>();
    std::printf ("[overfit] x0 loss %.3g -> %.3g after 400 steps (clip variance %.3g)\n", before, after, variance);
    EXPECT_LT (after, 0.01f * before);
    EXPECT_LT (after, 0.1f * variance); // far below what predicting the mean pose would give
}

// A context model must learn to use what it is given: each sample holds one random pose still, which only the given
// frames reveal, so at pure noise only a model that reads them can predict the rest.
TEST (Overfit, AContextModelLearnsToContinueTheFramesItIsGiven)
{
    torch::manual_seed (8);
    auto config = test::smallDenoiser (24, 1, 32);
    config.contextFrames = 6;
    Denoiser den (config);
    GaussianDiffusion d;
    auto gen = seededGenerator (8);
    TrainingStepOptions o;
    o.switches.conditionDropout = 0.0;
    torch::optim::Adam adam (den->parameters(), torch::optim::AdamOptions (3e-3));
    const auto music = torch::zeros ({ 16, 24, 64 });
    for (int step = 0; step < 300; ++step)
    {
        auto x0 = torch::randn ({ 16, 1, 26 }, gen).expand ({ 16, 24, 26 });
        auto terms = trainingStep (den, d, x0, music, o, gen);
        adam.zero_grad();
        terms.total.backward();
        adam.step();
    }
    torch::NoGradGuard noGrad;
    auto x0 = torch::randn ({ 16, 1, 26 }, gen).expand ({ 16, 24, 26 });
    auto t = torch::full ({ 16 }, 999, torch::kInt64);
    auto xt = d.qSample (x0, t, torch::randn (x0.sizes(), gen));
    const auto error = [&] (const torch::Tensor& given)
    {
        auto pred = den->forward (xt, t, den->encode (music), {}, givenPrefix (given, xt));
        return (pred - x0).narrow (1, 6, 18).pow (2).mean().item<float>();
    };
    const float blind = error ({}), told = error (x0.narrow (1, 0, 6));
    std::printf ("[context] x0 error of the frames after the 6 given: %.3g given, %.3g not (pose variance 1)\n", told,
                 blind);
    EXPECT_LT (told, 0.5f * blind) << "300 steps of a one-layer model: about a third of the blind error";
    EXPECT_GT (blind, 0.5f) << "without the given frames the pose cannot be known";
}
