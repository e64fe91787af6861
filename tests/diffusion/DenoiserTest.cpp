#include "ictus/Error.h"
#include "core/Threads.h"
#include "diffusion/Denoiser.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ictus;

namespace
{
DenoiserConfig smallConfig()
{
    DenoiserConfig c;
    c.layers = 2;
    c.latent = 32;
    c.ffn = 16;
    c.heads = 4;
    c.numFrames = 64;
    return c;
}

/** Gives every parameter (zero-initialised ones included) random values so no output is trivially zero. */
void randomize (torch::nn::Module& m, uint64_t seed)
{
    torch::manual_seed (seed);
    torch::NoGradGuard noGrad;
    for (auto& p : m.parameters())
        p.copy_ (torch::randn_like (p) * 0.2);
}
} // namespace

TEST (Denoiser, PaperPresetHas5881562TrainableParameters)
{
    Denoiser d (DenoiserConfig::paper());
    EXPECT_EQ (d->parameterCount(), 5881562); // spec §4.2
}

TEST (Denoiser, ParameterNamesAreTheReferenceKeys)
{
    Denoiser d (smallConfig());
    auto params = d->named_parameters();
    for (const auto* key :
         { "sequence_embedding", "joint_embed.weight", "time_embed.0.weight", "time_embed.2.bias", "proj.weight",
           "linear.bias", "out.weight", "temporal_decoder_blocks.0.sa_block.proj_out.emb_layers.1.weight",
           "temporal_decoder_blocks.1.ca_block.text_norm.weight",
           "temporal_decoder_blocks.1.ca_block.proj_out.out_layers.2.bias",
           "temporal_decoder_blocks.0.ffn.linear2.weight" })
        EXPECT_TRUE (params.contains (key)) << key;
    EXPECT_EQ (params.size(), size_t (13 + 2 * (14 + 16 + 10))); // top level 13; per layer sa 14, ca 16, ffn 10
}

TEST (Denoiser, FreshModelPredictsZeroBecauseOutputsAreZeroInitialised)
{
    Denoiser d (smallConfig());
    auto cond = d->encode (torch::randn ({ 2, 40, 64 }));
    auto y = d->forward (torch::randn ({ 2, 40, 26 }), torch::tensor ({ 3, 900 }, torch::kInt64), cond);
    EXPECT_EQ (y.sizes(), (std::vector<int64_t> { 2, 40, 26 }));
    EXPECT_EQ (y.abs().max().item<float>(), 0.0f);
}

TEST (Denoiser, FusedInferencePathEqualsTrainingPath)
{
    Denoiser d (smallConfig());
    randomize (*d, 1);
    auto x = torch::randn ({ 2, 40, 26 });
    auto t = torch::tensor ({ 10, 700 }, torch::kInt64);
    auto f = torch::randn ({ 2, 40, 64 });
    auto train = d->forward (x, t, d->encode (f));
    torch::NoGradGuard noGrad;
    auto infer = d->forward (x, t, d->encode (f));
    const float scale = train.abs().max().item<float>();
    EXPECT_GT (scale, 1e-2f);
    EXPECT_LT ((train - infer).abs().max().item<float>(), 1e-5f * scale); // float32 rounding of a different GEMM
}

TEST (Denoiser, Bfloat16StylizationIsGrantedOnlyWhereNativeAndStaysCloseToFloat32)
{
    Denoiser d (smallConfig());
    randomize (*d, 1);
    auto x = torch::randn ({ 1, 40, 26 });
    auto t = torch::tensor ({ 300 }, torch::kInt64);
    auto f = torch::randn ({ 1, 40, 64 });
    const auto trainFloat32 = d->forward (x, t, d->encode (f));
    ASSERT_EQ (d->useBfloat16Stylization (true), nativeBfloat16());
    EXPECT_TRUE (torch::equal (d->forward (x, t, d->encode (f)), trainFloat32)) << "grad mode (training) stays float32";
    torch::NoGradGuard noGrad;
    const auto fast = d->forward (x, t, d->encode (f));
    d->useBfloat16Stylization (false);
    const auto exact = d->forward (x, t, d->encode (f));
    const float scale = exact.abs().max().item<float>(), diff = (fast - exact).abs().max().item<float>();
    ASSERT_GT (scale, 1e-2f);
    if (nativeBfloat16())
    {
        EXPECT_GT (diff, 0.0f) << "the bfloat16 products were not used";
        EXPECT_LT (
            diff,
            1e-2f * scale); // bfloat16 keeps 8 bits of mantissa in (scale, shift); the paper preset measured 1.4e-3
    }
    else
        EXPECT_EQ (diff, 0.0f) << "no native bfloat16 here: float32 throughout";
}

namespace
{
/** Frames 20..29 of 30 masked out: changing them changes nothing in frames 0..19. */
void expectMaskedFramesIgnored (const DenoiserConfig& config)
{
    Denoiser d (config);
    randomize (*d, 2);
    torch::NoGradGuard noGrad;
    auto x = torch::randn ({ 1, 30, 26 });
    auto cond = d->encode (torch::randn ({ 1, 30, 64 }));
    auto mask = (torch::arange (30) < 20).to (torch::kFloat32).unsqueeze (0);
    auto t = torch::tensor ({ 500 }, torch::kInt64);
    auto a = d->forward (x, t, cond, mask);
    auto x2 = x.clone();
    x2.narrow (1, 20, 10).normal_();
    auto b = d->forward (x2, t, cond, mask);
    EXPECT_LT ((a.narrow (1, 0, 20) - b.narrow (1, 0, 20)).abs().max().item<float>(), 1e-5f);
    EXPECT_GT ((a.narrow (1, 20, 10) - b.narrow (1, 20, 10)).abs().max().item<float>(), 1e-3f);
}
} // namespace

TEST (Denoiser, MaskedFramesDoNotInfluenceValidFrames)
{
    expectMaskedFramesIgnored (smallConfig());
}

TEST (Denoiser, MaskedFramesDoNotInfluenceValidFramesThroughLocalMixing)
{
    auto c = smallConfig();
    c.localKernel = 5;
    expectMaskedFramesIgnored (c);
}

TEST (Denoiser, LocalMixingStartsAsIdentityAndSeesOnlyNeighbouringFrames)
{
    LocalMix mix (32, 5);
    torch::NoGradGuard noGrad;
    auto h = torch::randn ({ 1, 30, 32 });
    EXPECT_TRUE (torch::equal (mix (h, torch::Tensor()), h)) << "zero-initialised: a new layer changes nothing";
    randomize (*mix, 4);
    auto h2 = h.clone();
    h2[0][10] += torch::randn ({ 32 }); // not a constant: the layer norm would remove it
    auto changed = (mix (h2, torch::Tensor()) - mix (h, torch::Tensor())).abs().amax (2)[0] > 1e-6;
    for (int frame = 0; frame < 30; ++frame)
        EXPECT_EQ (changed[frame].item<bool>(), frame >= 8 && frame <= 12) << "frame " << frame;
}

TEST (Denoiser, LocalMixingAddsOnlyItsOwnParameters)
{
    auto c = smallConfig();
    Denoiser plain (c);
    c.localKernel = 5;
    Denoiser mixed (c);
    EXPECT_EQ (mixed->parameterCount() - plain->parameterCount(), c.layers * (2 * c.latent + 5 * c.latent + c.latent));
    EXPECT_EQ (mixed->named_parameters().size() - plain->named_parameters().size(), size_t (4 * c.layers));
}

TEST (Denoiser, UnconditionalEqualsZeroMusicFeatures)
{
    Denoiser d (smallConfig());
    randomize (*d, 3);
    torch::NoGradGuard noGrad;
    auto x = torch::randn ({ 1, 25, 26 });
    auto t = torch::tensor ({ 123 }, torch::kInt64);
    auto a = d->forward (x, t, d->unconditional (1));
    auto b = d->forward (x, t, d->encode (torch::zeros ({ 1, 25, 64 })));
    EXPECT_LT ((a - b).abs().max().item<float>(), 1e-5f);
}

TEST (Denoiser, TimestepEmbeddingIsCosineHalfFirst)
{
    auto e = timestepEmbedding (torch::tensor ({ 0, 7 }, torch::kInt64), 128);
    EXPECT_FLOAT_EQ (e[0][0].item<float>(), 1.0f);
    EXPECT_FLOAT_EQ (e[0][64].item<float>(), 0.0f);
    const double f1 = std::exp (-std::log (10000.0) / 64.0);
    EXPECT_NEAR (e[1][1].item<float>(), std::cos (7.0 * f1), 1e-6);
    EXPECT_NEAR (e[1][65].item<float>(), std::sin (7.0 * f1), 1e-6);
}

TEST (Denoiser, RefusesMoreFramesThanThePositionTable)
{
    Denoiser d (smallConfig());
    auto cond = d->unconditional (1);
    EXPECT_THROW (d->forward (torch::zeros ({ 1, 65, 26 }), torch::zeros ({ 1 }, torch::kInt64), cond), Error);
    EXPECT_THROW (d->encode (torch::zeros ({ 1, 10, 63 })), Error);
}

TEST (Denoiser, ConfigRoundTripsThroughJson)
{
    auto c = smallConfig();
    auto back = DenoiserConfig::fromJson (c.toJson());
    EXPECT_EQ (back.layers, 2);
    EXPECT_EQ (back.latent, 32);
    EXPECT_EQ (back.numFrames, 64);
    EXPECT_EQ (back.localKernel, 0);
    c.localKernel = 7;
    EXPECT_EQ (DenoiserConfig::fromJson (c.toJson()).localKernel, 7);
    DenoiserConfig bad = c;
    bad.heads = 5;
    EXPECT_THROW (bad.validate(), Error);
    bad = c;
    bad.localKernel = 4;
    EXPECT_THROW (bad.validate(), Error) << "an even kernel has no centre frame";
    c.contextFrames = 45;
    EXPECT_EQ (DenoiserConfig::fromJson (c.toJson()).contextFrames, 45);
    EXPECT_EQ (DenoiserConfig::fromJson (smallConfig().toJson()).contextFrames, 0);
    bad = c;
    bad.contextFrames = -1;
    EXPECT_THROW (bad.validate(), Error);
}

TEST (Denoiser, SplitStylizationIsReadBackAndAnUnknownOneIsRefused)
{
    auto c = smallConfig();
    EXPECT_FALSE (DenoiserConfig::fromJson (c.toJson()).splitStylization);
    auto old = c.toJson();
    old.erase ("stylization"); // a model saved before the key existed
    EXPECT_FALSE (DenoiserConfig::fromJson (old).splitStylization);
    c.splitStylization = true;
    EXPECT_TRUE (DenoiserConfig::fromJson (c.toJson()).splitStylization);
    auto bad = c.toJson();
    bad["stylization"] = "per_step";
    EXPECT_THROW (DenoiserConfig::fromJson (bad), Error);
    bad["stylization"] = 1;
    EXPECT_THROW (DenoiserConfig::fromJson (bad), Error);
}

TEST (Denoiser, SplitStylizationTakesTheMusicPartFromTheConditionAndTheTimePartAtEachStep)
{
    auto c = smallConfig();
    c.splitStylization = true;
    Denoiser d (c);
    randomize (*d, 4);
    auto params = d->named_parameters();
    EXPECT_TRUE (params.contains ("temporal_decoder_blocks.1.ffn.proj_out.music_emb_layers.1.weight"));
    EXPECT_EQ (params.size(), size_t (13 + 2 * (14 + 16 + 10 + 3 * 2))); // a weight and a bias more per block
    const auto x = torch::randn ({ 2, 40, 26 }), f = torch::randn ({ 2, 40, 64 });
    const auto t = torch::tensor ({ 10, 700 }, torch::kInt64);
    const auto train = d->forward (x, t, d->encode (f)); // the modules' own path, in grad mode
    torch::NoGradGuard noGrad;
    const auto cond = d->encode (f);
    ASSERT_EQ (cond.style.size(), 2u);
    EXPECT_EQ (cond.style[0].sizes(), (std::vector<int64_t> { 2, 40, 3 * 2 * 32 }));
    // the music's part is each block's music Linear of silu(linear(proj(m))), nothing of t
    auto sa = d->layers[1]->sa_block->proj_out;
    const auto byHand = sa->musicLinear (torch::silu (d->linear (d->proj (f))));
    EXPECT_LT ((cond.style[1].narrow (-1, 0, 2 * 32) - byHand).abs().max().item<float>(), 1e-5f);
    const auto infer = d->forward (x, t, cond); // fused products, the music part reused
    const float scale = train.abs().max().item<float>();
    EXPECT_GT (scale, 1e-2f);
    EXPECT_LT ((train - infer).abs().max().item<float>(), 1e-5f * scale);
    // the music part is what the condition holds: without it the result changes
    auto noMusic = cond;
    for (auto& s : noMusic.style)
        s = torch::zeros_like (s);
    EXPECT_GT ((d->forward (x, t, noMusic) - infer).abs().max().item<float>(), 1e-3f * scale);
    // a condition of the other stylization is refused
    Denoiser perFrame (smallConfig());
    EXPECT_THROW (d->forward (x, t, perFrame->encode (f)), Error);
    EXPECT_THROW (perFrame->forward (x, t, cond), Error);
}

TEST (Denoiser, AContextModelStartsAsTheModelWithoutContextAndThenReadsTheGivenFrames)
{
    auto c = smallConfig();
    Denoiser plain (c);
    randomize (*plain, 5);
    c.contextFrames = 8;
    Denoiser context (c);
    EXPECT_EQ (context->parameterCount() - plain->parameterCount(), 27 * c.latent + c.latent);
    torch::NoGradGuard noGrad;
    auto target = context->named_parameters();
    for (const auto& p : plain->named_parameters())
        target[p.key()].copy_ (p.value());
    auto x = torch::randn ({ 2, 20, 26 });
    auto t = torch::tensor ({ 10, 900 }, torch::kInt64);
    auto cond = plain->encode (torch::randn ({ 2, 20, 64 }));
    auto given = givenPrefix (torch::randn ({ 2, 8, 26 }), x);
    auto before = plain->forward (x, t, cond);
    EXPECT_TRUE (torch::allclose (context->forward (x, t, cond, {}, given), before, 1e-5, 1e-6)) << "zero-initialised";
    context->context_embed->weight.normal_ (0.0, 0.2);
    EXPECT_GT ((context->forward (x, t, cond, {}, given) - before).abs().max().item<float>(), 1e-3f);
    context->context_embed->bias.normal_ (0.0, 0.2);
    EXPECT_TRUE (torch::allclose (context->forward (x, t, cond), context->forward (x, t, cond, {}, givenPrefix ({}, x)),
                                  1e-5, 1e-6))
        << "nothing given reads as an all-zero given input";
    EXPECT_THROW (context->forward (x, t, cond, {}, torch::zeros ({ 2, 20, 26 })), Error)
        << "the flag column is missing";
}

TEST (Denoiser, GivenPrefixHoldsTheKnownFramesAndAFlagAndRefusesAMisfit)
{
    auto x = torch::zeros ({ 2, 10, 26 });
    auto known = torch::randn ({ 2, 3, 26 });
    auto given = givenPrefix (known, x);
    ASSERT_EQ (given.sizes(), at::IntArrayRef ({ 2, 10, 27 }));
    EXPECT_TRUE (torch::equal (given.narrow (1, 0, 3).narrow (2, 0, 26), known));
    EXPECT_TRUE (torch::equal (given.narrow (1, 0, 3).select (2, 26), torch::ones ({ 2, 3 })));
    EXPECT_TRUE (torch::equal (given.narrow (1, 3, 7), torch::zeros ({ 2, 7, 27 })));
    EXPECT_TRUE (torch::equal (givenPrefix ({}, x), torch::zeros ({ 2, 10, 27 })));
    EXPECT_THROW (givenPrefix (torch::zeros ({ 2, 11, 26 }), x), Error);
    EXPECT_THROW (givenPrefix (torch::zeros ({ 1, 3, 26 }), x), Error);
}
