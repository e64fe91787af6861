#pragma once

// The Diffusion-Conductor denoiser (spec §4): MotionDiffuse's linear-attention transformer conditioned on
// per-frame music features. Parameter names equal the reference MotionTransformer state_dict keys (without the
// music encoder, which a DiffusionModel owns beside it), so importing is a name mapping.

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <vector>

namespace ictus
{

/** Sizes of the denoiser (spec §4.1). */
struct DenoiserConfig
{
    int inputFeats = 26;  ///< 13 joints x 2, joint-major
    int numFrames = 1800; ///< rows of the learned position table: the longest window
    int layers = 8;
    int latent = 128;    ///< model width D
    int ffn = 64;        ///< FFN hidden width
    int heads = 8;       ///< D / heads is the head width (16)
    int musicFeats = 64; ///< the music encoder's feature width
    int localKernel =
        0; ///< odd width of a per-channel temporal convolution after each layer (0 = none, as the reference)
    int contextFrames =
        0; ///< the most leading frames trained as given clean motion (givenPrefix); 0 = none, as the reference
    bool splitStylization = false; ///< each stylization's scale and shift as a part from the timestep plus a part
                                   ///< from the music, which a MusicCondition holds (not in the reference: there
                                   ///< they come from the sum of the two, so every step recomputes them per frame)

    /** The time-embedding (and music) width, 4 x latent = 512 in the paper preset. */
    int timeEmbed() const { return 4 * latent; }

    /** The paper's sizes: 8 layers, latent 128, FFN 64, 8 heads, 1800 positions. */
    static DenoiserConfig paper() { return {}; }

    /** Throws ictus::Error when the sizes are inconsistent. */
    void validate() const;

    nlohmann::json toJson() const;
    static DenoiserConfig fromJson (const nlohmann::json& json);
};

/** The music condition of one piece (or window), computed once and reused by every denoising step. */
struct MusicCondition
{
    torch::Tensor emb;                       ///< linear(proj(m)): (B, T, 512), or (B, 1, 512) when constant
    std::vector<torch::Tensor> crossContext; ///< per layer: softmax_T(K)^T V per head, (B, H, d, d)
    std::vector<torch::Tensor> style; ///< split stylization only, per layer: the music's part of the scale and shift
                                      ///< of its 3 blocks, (B, T|1, 3 x 2D)
    int frames = 0;                          ///< T of the music features it came from

    /** The batch size. */
    int64_t batch() const { return emb.size (0); }
};

/** StylizationBlock: LN(Y)(1 + scale) + shift from the embedding, then SiLU and a zero-initialised Linear. Split:
    (scale, shift) = emb_layers(time embedding) + music_emb_layers(music embedding). */
struct StylizationBlockImpl : torch::nn::Module
{
    StylizationBlockImpl (int latent, int timeEmbed, bool split = false);

    /** Applies the block given its (scale, shift) parameters, (B, T|1, 2D). */
    torch::Tensor forward (const torch::Tensor& y, const torch::Tensor& scaleShift);

    torch::nn::Linear embLinear { nullptr }, outLinear { nullptr }, musicLinear { nullptr };
    torch::nn::Sequential emb_layers { nullptr }, out_layers { nullptr }, music_emb_layers { nullptr };
    torch::nn::LayerNorm norm { nullptr };
};
TORCH_MODULE (StylizationBlock);

/** Linear self-attention over time with a key/value mask (spec §4.4). */
struct SelfAttentionImpl : torch::nn::Module
{
    SelfAttentionImpl (int latent, int heads, int timeEmbed, bool split);

    /** h + Styl(Y); mask (B, T, 1) of 0/1 or undefined for all frames valid. */
    torch::Tensor forward (const torch::Tensor& h, const torch::Tensor& scaleShift, const torch::Tensor& mask);

    int heads;
    torch::nn::LayerNorm norm { nullptr };
    torch::nn::Linear query { nullptr }, key { nullptr }, value { nullptr };
    StylizationBlock proj_out { nullptr };
};
TORCH_MODULE (SelfAttention);

/** Linear cross-attention over the music features; its context depends only on the music. */
struct CrossAttentionImpl : torch::nn::Module
{
    CrossAttentionImpl (int latent, int heads, int timeEmbed, bool split);

    /** The per-head context softmax_N(K)^T V from the 512-wide music stream xf (B, N, 512): (B, H, d, d). */
    torch::Tensor context (const torch::Tensor& xf);

    /** h + Styl(softmax(Q) C). */
    torch::Tensor forward (const torch::Tensor& h, const torch::Tensor& scaleShift, const torch::Tensor& context);

    int heads;
    torch::nn::LayerNorm norm { nullptr }, text_norm { nullptr };
    torch::nn::Linear query { nullptr }, key { nullptr }, value { nullptr };
    StylizationBlock proj_out { nullptr };
};
TORCH_MODULE (CrossAttention);

/** The FFN without pre-norm: h + Styl(W2 GELU(W1 h)). */
struct FeedForwardImpl : torch::nn::Module
{
    FeedForwardImpl (int latent, int ffn, int timeEmbed, bool split);

    torch::Tensor forward (const torch::Tensor& h, const torch::Tensor& scaleShift);

    torch::nn::Linear linear1 { nullptr }, linear2 { nullptr };
    StylizationBlock proj_out { nullptr };
};
TORCH_MODULE (FeedForward);

/** Local temporal mixing (not in the reference): h + depthwise Conv1d over time of LN(h), zero-initialised. */
struct LocalMixImpl : torch::nn::Module
{
    LocalMixImpl (int latent, int kernel);

    /** h (B, T, D) -> (B, T, D); frames outside the mask (B, T, 1) are not seen. */
    torch::Tensor forward (const torch::Tensor& h, const torch::Tensor& mask);

    torch::nn::LayerNorm norm { nullptr };
    torch::nn::Conv1d conv { nullptr };
};
TORCH_MODULE (LocalMix);

/** One decoder layer: self-attention, cross-attention, FFN, and the optional local mixing. */
struct DecoderLayerImpl : torch::nn::Module
{
    DecoderLayerImpl (const DenoiserConfig& config);

    SelfAttention sa_block { nullptr };
    CrossAttention ca_block { nullptr };
    FeedForward ffn { nullptr };
    LocalMix local_mix { nullptr }; ///< only when config.localKernel > 0
};
TORCH_MODULE (DecoderLayer);

/** The denoiser: predicts x0 (or epsilon) from x_t, t and a MusicCondition. */
struct DenoiserImpl : torch::nn::Module
{
    explicit DenoiserImpl (const DenoiserConfig& config = DenoiserConfig::paper());

    /** The condition from music features (B, T, musicFeats: 64, or 67 with the beat phase) (zeroed samples or frames
     * act as dropped conditions). */
    MusicCondition encode (const torch::Tensor& musicFeatures);

    /** The condition of "no music" (all features zero), batch B: constant over time, so cheap. */
    MusicCondition unconditional (int64_t batch);

    /** x (B, T, 26), t (B) int64 in 0..999, mask (B, T) of 0/1 or undefined = all valid, `given` (B, T, 27) of
        frames known clean (givenPrefix; only a model with contextFrames > 0 reads it). Returns (B, T, 26). */
    torch::Tensor forward (const torch::Tensor& x, const torch::Tensor& t, const MusicCondition& condition,
                           const torch::Tensor& mask = {}, const torch::Tensor& given = {});

    /** The number of trainable parameters. */
    int64_t parameterCount() const;

    /** Asks for the stylization products (most of a call's arithmetic) in bfloat16 outside grad mode: granted only
        on a CPU that multiplies bfloat16 natively (nativeBfloat16) with the weights on the CPU. Returns whether it
        is in use. Off by default: the reference's arithmetic is float32 throughout. */
    bool useBfloat16Stylization (bool wanted);

    DenoiserConfig config;
    torch::Tensor sequence_embedding;
    torch::nn::Linear joint_embed { nullptr }, proj { nullptr }, linear { nullptr }, out { nullptr };
    torch::nn::Linear context_embed { nullptr }; ///< only when config.contextFrames > 0: given frames, zero-initialised
    torch::nn::Sequential time_embed { nullptr };
    torch::nn::ModuleList temporal_decoder_blocks { nullptr };
    std::vector<DecoderLayer> layers;

private:
    bool prepareFusedEmb(); ///< outside grad mode: (re)fuses the emb weights if stale and returns true
    std::vector<torch::Tensor> stylizationParams (const torch::Tensor& act, const torch::Tensor& act16, size_t layer,
                                                  bool fused, bool music = false);
    MusicCondition conditionFrom (const torch::Tensor& m);
    std::vector<torch::nn::Linear> embLinears (size_t layer, bool music = false) const;
    int64_t embWeightsVersion() const;
    void fuseEmbWeights();
    std::vector<torch::Tensor> fusedEmbWeights,
        fusedEmbBiases; ///< per layer, its 3 stylization emb Linears as one GEMM (inference only)
    std::vector<torch::Tensor> fusedEmbWeights16, fusedEmbBiases16; ///< the same in bfloat16
    std::vector<torch::Tensor> fusedMusicWeights, fusedMusicBiases; ///< split: the music Linears, fused the same way
    bool bfloat16Stylization = false;
    int64_t fusedVersion = -1; ///< the weights' version counters when fused (refused when stale)
};
TORCH_MODULE (Denoiser);

/** The `given` input (B, T, F + 1) of motion (B, T, F) on the frames marked 1 in `frames` (B, T): the motion there
    and a 1, zeros elsewhere. */
torch::Tensor givenInput (const torch::Tensor& motion, const torch::Tensor& frames);

/** The `given` input for x (B, T, F) whose first K frames are the clean motion `known` (B, K, F): (B, T, F + 1), the
    motion then a 1 on known frames, zeros elsewhere; K = 0 or undefined `known`: all zeros (nothing given). */
torch::Tensor givenPrefix (const torch::Tensor& known, const torch::Tensor& x);

/** The sinusoidal timestep embedding, cosine half first (spec §4.3): (B) -> (B, dim). */
torch::Tensor timestepEmbedding (const torch::Tensor& t, int dim);

} // namespace ictus
