#include "models/MusicEncoder.h"

#include "ictus/Error.h"
#include "models/SyncableBatchNorm.h"

#include <gtest/gtest.h>

using namespace ictus;

TEST (MusicEncoder, ParameterCountEqualsReference)
{
    MusicEncoder encoder;
    EXPECT_EQ (parameterCount (*encoder), 71104);
}

TEST (MusicEncoder, ParameterNamesEqualReferenceKeys)
{
    MusicEncoder encoder;
    const auto params = encoder->named_parameters();
    const auto buffers = encoder->named_buffers();
    for (const char* key :
         { "conv1.0.conv2d_layer.0.weight", "conv1.2.conv2d_layer.1.bias", "conv2.0.residual.0.weight",
           "conv2.0.residual.1.weight", "conv3.1.conv2d_layer.0.bias", "conv4.0.weight", "conv4.1.bias" })
        EXPECT_NE (params.find (key), nullptr) << key;
    for (const char* key :
         { "conv1.0.conv2d_layer.1.running_mean", "conv2.0.residual.1.running_var", "conv4.1.num_batches_tracked" })
        EXPECT_NE (buffers.find (key), nullptr) << key;
    EXPECT_EQ (params.size(), 36u);
    EXPECT_EQ (buffers.size(), 27u);
}

TEST (MusicEncoder, OutputFramesAreCeilOfThirdForOddLengths)
{
    torch::manual_seed (1);
    MusicEncoder encoder;
    encoder->eval();
    torch::NoGradGuard noGrad;
    for (int64_t frames : { 4, 5, 89, 90, 91, 901, 902 })
    {
        const auto out = encoder->forward (torch::rand ({ 2, frames, 128 }));
        EXPECT_EQ (out.sizes(), (std::vector<int64_t> { 2, (frames + 2) / 3, 64 })) << frames;
    }
}

TEST (MusicEncoder, SixHundredSecondsGiveEighteenThousandFrames)
{
    MusicEncoder encoder;
    encoder->eval();
    c10::InferenceMode inference;
    const auto out = encoder->forward (torch::rand ({ 1, 600 * 90, 128 }));
    EXPECT_EQ (out.sizes(), (std::vector<int64_t> { 1, 18000, 64 }));
    EXPECT_TRUE (torch::isfinite (out).all().item<bool>());
}

TEST (MusicEncoder, PiecewiseEvalEncodingEqualsOneWholePass)
{
    torch::manual_seed (11);
    MusicEncoder encoder;
    encoder->eval();
    c10::InferenceMode inference;
    for (int64_t frames : { 1800 + 97, 2 * 1800 + 1 })
    {
        const auto mel = torch::rand ({ 1, frames, 128 });
        const auto piecewise = encoder->forward (mel), whole = encoder->forwardWhole (mel);
        ASSERT_EQ (piecewise.sizes(), whole.sizes());
        const auto error = (piecewise - whole).abs().max().item<float>();
        std::printf ("%lld frames: piecewise vs whole max abs difference %.3g\n", (long long) frames, error);
        EXPECT_LT (error, 1e-5f);
    }
}

TEST (MusicEncoder, ChannelsLastLayoutGivesTheReferenceLayoutsFeaturesWithinFloatRounding)
{
    torch::manual_seed (12);
    MusicEncoder encoder;
    encoder->eval();
    {
        torch::NoGradGuard noGrad; // running statistics of their own, so that every BatchNorm changes its input
        for (auto& b : encoder->named_buffers())
            if (b.key().find ("running_var") != std::string::npos)
                b.value().uniform_ (0.5, 2.0);
            else if (b.key().find ("running_mean") != std::string::npos)
                b.value().uniform_ (-0.5, 0.5);
    }
    c10::InferenceMode inference;
    for (int64_t frames : { 4, 5, 91, 1800 + 97 }) // the shortest input reflects rows of two
    {
        const auto mel = torch::rand ({ 2, frames, 128 });
        const auto reference = encoder->forward (mel);
        encoder->useChannelsLast (true);
        const auto fast = encoder->forward (mel);
        encoder->useChannelsLast (false);
        ASSERT_EQ (fast.sizes(), reference.sizes());
        const auto error = (fast - reference).abs().max().item<float>();
        const auto scale = reference.abs().max().item<float>();
        std::printf ("%lld frames: channels-last vs reference layout max abs difference %.3g (scale %.3g)\n",
                     (long long) frames, error, scale);
        EXPECT_LT (error, 1e-5f * scale) << frames;
        EXPECT_TRUE (torch::equal (encoder->forward (mel), reference)) << "switched back: the reference's ops";
    }
}

TEST (MusicEncoder, TooShortMelIsAClearError)
{
    MusicEncoder encoder;
    torch::NoGradGuard noGrad;
    EXPECT_THROW (encoder->forward (torch::rand ({ 1, 3, 128 })), Error);
    EXPECT_THROW (encoder->forward (torch::rand ({ 1, 90, 64 })), Error);
    EXPECT_THROW (encoder->forward (torch::rand ({ 90, 128 })), Error);
}

TEST (MusicEncoder, ConvolutionPadsByReflectionAtShortInputs)
{
    // A constant input stays constant under reflection (zero padding would change the edge rows).
    torch::manual_seed (2);
    Conv2dResLayer layer (1, 4, Conv2dResLayerImpl::Residual::none);
    layer->eval();
    torch::NoGradGuard noGrad;
    const auto x = torch::full ({ 1, 1, 2, 5 }, 0.7f);
    const auto y = layer->forward (x);
    const auto expected = y.index ({ 0, torch::indexing::Slice(), 0, 2 }).reshape ({ 1, 4, 1, 1 }).expand_as (y);
    EXPECT_LT ((y - expected).abs().max().item<float>(), 1e-6f);

    auto* conv = layer->modules (false)[0]->as<torch::nn::Sequential>();
    ASSERT_NE (conv, nullptr);
    const auto manual = torch::nn::functional::conv2d (
        torch::nn::functional::pad (x, torch::nn::functional::PadFuncOptions ({ 1, 1, 1, 1 }).mode (torch::kReflect)),
        (*conv)[0]->named_parameters()["weight"],
        torch::nn::functional::Conv2dFuncOptions().bias ((*conv)[0]->named_parameters()["bias"]));
    auto* batchNorm = (*conv)[1]->as<SyncableBatchNorm>();
    ASSERT_NE (batchNorm, nullptr);
    const auto bnReLU = (*conv)[2]->as<torch::nn::ReLU>()->forward (batchNorm->forward (manual));
    EXPECT_LT ((y - bnReLU).abs().max().item<float>(), 1e-6f);
}

TEST (MusicEncoder, BatchNormTrainModeUsesBatchStatisticsAndEvalModeRunningOnes)
{
    torch::manual_seed (3);
    MusicEncoder encoder;
    torch::NoGradGuard noGrad;
    const auto mel = torch::rand ({ 2, 30, 128 }) * 0.1f + 0.5f;
    encoder->eval();
    const auto evalBefore = encoder->forward (mel);
    encoder->train();
    const auto trainOut = encoder->forward (mel);
    // Train mode normalises the head's output with batch statistics: per channel mean ~0 over (B, T).
    EXPECT_LT (trainOut.mean (std::vector<int64_t> { 0, 1 }).abs().max().item<float>(), 1e-4f);
    EXPECT_GT ((trainOut - evalBefore).abs().max().item<float>(), 1e-3f);
    encoder->eval();
    const auto evalAfter = encoder->forward (mel);
    // The train-mode pass updated the running statistics, so eval output moved.
    EXPECT_GT ((evalAfter - evalBefore).abs().max().item<float>(), 1e-6f);
    EXPECT_TRUE (torch::allclose (evalAfter, encoder->forward (mel)));
}

TEST (MusicEncoder, ItsBatchNormsComputeWhatTorchsDoInBothModes)
{
    torch::manual_seed (4);
    auto ours = SyncableBatchNorm2d (3);
    torch::nn::BatchNorm2d torchs (3);
    torch::NoGradGuard noGrad;
    ours->weight.uniform_ (0.5, 1.5), ours->bias.uniform_ (-0.5, 0.5);
    torchs->weight.copy_ (ours->weight), torchs->bias.copy_ (ours->bias);
    for (int step = 0; step < 3; ++step)
    {
        const auto x = torch::randn ({ 4, 3, 5, 6 }) * 2.0f + 1.0f;
        EXPECT_TRUE (torch::allclose (ours->forward (x), torchs->forward (x), 1e-6, 1e-6)) << "training step " << step;
    }
    EXPECT_TRUE (torch::allclose (ours->running_mean, torchs->running_mean));
    EXPECT_TRUE (torch::allclose (ours->running_var, torchs->running_var));
    EXPECT_EQ (ours->num_batches_tracked.item<int64_t>(), 3);
    ours->eval(), torchs->eval();
    const auto x = torch::randn ({ 2, 3, 5, 6 });
    EXPECT_TRUE (torch::allclose (ours->forward (x), torchs->forward (x), 1e-6, 1e-6));
    std::vector<std::string> names;
    for (const auto& p : ours->named_parameters())
        names.push_back (p.key());
    for (const auto& b : ours->named_buffers())
        names.push_back (b.key());
    EXPECT_EQ (names,
               (std::vector<std::string> { "weight", "bias", "running_mean", "running_var", "num_batches_tracked" }))
        << "checkpoints keep their names";
    EXPECT_THROW (SyncableBatchNorm1d (3)->forward (torch::zeros ({ 2, 3, 4, 5 })), Error);
}
