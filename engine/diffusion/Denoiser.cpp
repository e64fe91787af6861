#include "diffusion/Denoiser.h"

#include "ictus/Error.h"
#include "core/Threads.h"
#include "models/ConfigJson.h"

#include <cmath>

namespace ictus
{
namespace nn = torch::nn;

namespace
{
nn::Linear zeroLinear (int in, int out)
{
    nn::Linear l (in, out);
    torch::NoGradGuard noGrad;
    l->weight.zero_();
    l->bias.zero_();
    return l;
}

nn::LayerNorm layerNorm (int width)
{
    return nn::LayerNorm (nn::LayerNormOptions ({ width }).eps (1e-5));
}

/** Splits (B, T, H*d) into heads (B, H, T, d). */
torch::Tensor toHeads (const torch::Tensor& x, int heads)
{
    return x.view ({ x.size (0), x.size (1), heads, -1 }).transpose (1, 2);
}

/** Merges heads (B, H, T, d) back into (B, T, H*d). */
torch::Tensor fromHeads (const torch::Tensor& y)
{
    return y.transpose (1, 2).reshape ({ y.size (0), y.size (2), -1 });
}

/** softmax over each head's features of Q, times the per-head context C (B, H, d, d). */
torch::Tensor attend (const torch::Tensor& q, const torch::Tensor& context, int heads)
{
    return fromHeads (torch::matmul (toHeads (q, heads).softmax (-1), context));
}

/** The per-head context softmax_T(K)^T V, (B, H, d, d), from K and V (B, T, H*d). */
torch::Tensor contextOf (const torch::Tensor& k, const torch::Tensor& v, int heads)
{
    auto kh = toHeads (k, heads).softmax (2);
    return torch::matmul (kh.transpose (2, 3), toHeads (v, heads));
}
} // namespace

void DenoiserConfig::validate() const
{
    check (inputFeats > 0 && numFrames > 0 && layers > 0 && ffn > 0 && musicFeats > 0,
           "denoiser config: every size must be positive");
    check (contextFrames >= 0,
           "denoiser config: context_frames must not be negative, got " + std::to_string (contextFrames));
    check (localKernel == 0 || (localKernel > 0 && localKernel % 2 == 1),
           "denoiser config: local_kernel must be 0 or odd, got " + std::to_string (localKernel));
    check (heads > 0 && latent % heads == 0, "denoiser config: latent " + std::to_string (latent)
                                                 + " is not a multiple of heads " + std::to_string (heads));
    // About what the layers hold (the paper preset: 5.6 of its 5.9 M), so that a corrupt config is refused before
    // a model of that size is allocated; the bound is 17 times the paper's.
    const double d = latent, parameters = double (layers) * (40.0 * d * d + 2.0 * d * ffn) + double (numFrames) * d
                                          + double (musicFeats) * musicFeats + double (inputFeats) * d
                                          + double (localKernel) * d;
    check (parameters <= 1e8, "denoiser config: about " + std::to_string (std::llround (parameters / 1e6))
                                  + " M parameters, more than the 100 M this build loads");
}

nlohmann::json DenoiserConfig::toJson() const
{
    return { { "input_feats", inputFeats },
             { "num_frames", numFrames },
             { "num_layers", layers },
             { "latent_dim", latent },
             { "ff_size", ffn },
             { "num_heads", heads },
             { "music_feats", musicFeats },
             { "local_kernel", localKernel },
             { "context_frames", contextFrames },
             { "stylization", splitStylization ? "split" : "per_frame" } };
}

DenoiserConfig DenoiserConfig::fromJson (const nlohmann::json& j)
{
    DenoiserConfig c;
    try
    {
        c.inputFeats = configInt (j, "input_feats", c.inputFeats, "denoiser config");
        c.numFrames = configInt (j, "num_frames", c.numFrames, "denoiser config");
        c.layers = configInt (j, "num_layers", c.layers, "denoiser config");
        c.latent = configInt (j, "latent_dim", c.latent, "denoiser config");
        c.ffn = configInt (j, "ff_size", c.ffn, "denoiser config");
        c.heads = configInt (j, "num_heads", c.heads, "denoiser config");
        c.musicFeats = configInt (j, "music_feats", c.musicFeats, "denoiser config");
        c.localKernel = configInt (j, "local_kernel", c.localKernel, "denoiser config");
        c.contextFrames = configInt (j, "context_frames", c.contextFrames, "denoiser config");
        const auto stylization = j.value ("stylization", std::string ("per_frame"));
        check (stylization == "per_frame" || stylization == "split",
               "denoiser config: stylization must be per_frame or split, got " + stylization);
        c.splitStylization = stylization == "split";
    }
    catch (const nlohmann::json::exception& e)
    {
        throw Error (std::string ("denoiser config: ") + e.what());
    }
    c.validate();
    return c;
}

torch::Tensor givenInput (const torch::Tensor& motion, const torch::Tensor& frames)
{
    auto g = frames.to (motion.options()).unsqueeze (-1);
    return torch::cat ({ motion * g, g }, -1);
}

torch::Tensor givenPrefix (const torch::Tensor& known, const torch::Tensor& x)
{
    const auto batch = x.size (0), frames = x.size (1);
    const int64_t K = known.defined() ? known.size (1) : 0;
    check (K == 0 || (known.dim() == 3 && known.size (0) == batch && known.size (2) == x.size (2) && K <= frames),
           "denoiser: the given frames " + (known.defined() ? c10::str (known.sizes()) : std::string()) + " do not fit "
               + c10::str (x.sizes()));
    auto motion = torch::zeros_like (x);
    if (K > 0)
        motion.narrow (1, 0, K).copy_ (known);
    return givenInput (motion, (torch::arange (frames, torch::kInt64) < K).unsqueeze (0).expand ({ batch, frames }));
}

torch::Tensor timestepEmbedding (const torch::Tensor& t, int dim)
{
    const int half = dim / 2;
    auto freqs = torch::exp (-std::log (10000.0) * torch::arange (0, half, torch::kFloat32) / half);
    auto args = t.to (torch::kFloat32).unsqueeze (1) * freqs.unsqueeze (0);
    return torch::cat ({ torch::cos (args), torch::sin (args) }, -1);
}

StylizationBlockImpl::StylizationBlockImpl (int latent, int timeEmbed, bool split)
{
    embLinear = nn::Linear (timeEmbed, 2 * latent);
    outLinear = zeroLinear (latent, latent);
    emb_layers = register_module ("emb_layers", nn::Sequential (nn::SiLU(), embLinear));
    if (split)
    {
        musicLinear = nn::Linear (timeEmbed, 2 * latent);
        music_emb_layers = register_module ("music_emb_layers", nn::Sequential (nn::SiLU(), musicLinear));
    }
    norm = register_module ("norm", layerNorm (latent));
    out_layers = register_module ("out_layers", nn::Sequential (nn::SiLU(), nn::Dropout (0.0), outLinear));
}

torch::Tensor StylizationBlockImpl::forward (const torch::Tensor& y, const torch::Tensor& scaleShift)
{
    auto parts = scaleShift.chunk (2, -1);
    auto z = torch::addcmul (parts[1], norm (y), parts[0] + 1.0);
    return outLinear (torch::silu (z));
}

SelfAttentionImpl::SelfAttentionImpl (int latent, int heads_, int timeEmbed, bool split) : heads (heads_)
{
    norm = register_module ("norm", layerNorm (latent));
    query = register_module ("query", nn::Linear (latent, latent));
    key = register_module ("key", nn::Linear (latent, latent));
    value = register_module ("value", nn::Linear (latent, latent));
    proj_out = register_module ("proj_out", StylizationBlock (latent, timeEmbed, split));
}

torch::Tensor SelfAttentionImpl::forward (const torch::Tensor& h, const torch::Tensor& scaleShift,
                                          const torch::Tensor& mask)
{
    auto xn = norm (h);
    auto k = key (xn);
    auto v = value (xn);
    if (mask.defined())
    {
        k = k + (1.0 - mask) * -1000000.0;
        v = v * mask;
    }
    auto y = attend (query (xn), contextOf (k, v, heads), heads);
    return h + proj_out (y, scaleShift);
}

CrossAttentionImpl::CrossAttentionImpl (int latent, int heads_, int timeEmbed, bool split) : heads (heads_)
{
    norm = register_module ("norm", layerNorm (latent));
    text_norm = register_module ("text_norm", layerNorm (timeEmbed));
    query = register_module ("query", nn::Linear (latent, latent));
    key = register_module ("key", nn::Linear (timeEmbed, latent));
    value = register_module ("value", nn::Linear (timeEmbed, latent));
    proj_out = register_module ("proj_out", StylizationBlock (latent, timeEmbed, split));
}

torch::Tensor CrossAttentionImpl::context (const torch::Tensor& xf)
{
    auto xn = text_norm (xf);
    return contextOf (key (xn), value (xn), heads);
}

torch::Tensor CrossAttentionImpl::forward (const torch::Tensor& h, const torch::Tensor& scaleShift,
                                           const torch::Tensor& ctx)
{
    return h + proj_out (attend (query (norm (h)), ctx, heads), scaleShift);
}

FeedForwardImpl::FeedForwardImpl (int latent, int ffnWidth, int timeEmbed, bool split)
{
    linear1 = register_module ("linear1", nn::Linear (latent, ffnWidth));
    linear2 = register_module ("linear2", zeroLinear (ffnWidth, latent));
    proj_out = register_module ("proj_out", StylizationBlock (latent, timeEmbed, split));
}

torch::Tensor FeedForwardImpl::forward (const torch::Tensor& h, const torch::Tensor& scaleShift)
{
    return h + proj_out (linear2 (torch::gelu (linear1 (h))), scaleShift);
}

LocalMixImpl::LocalMixImpl (int latent, int kernel)
{
    norm = register_module ("norm", layerNorm (latent));
    conv = register_module (
        "conv", nn::Conv1d (nn::Conv1dOptions (latent, latent, kernel).padding (kernel / 2).groups (latent)));
    torch::NoGradGuard noGrad;
    conv->weight.zero_();
    conv->bias.zero_();
}

torch::Tensor LocalMixImpl::forward (const torch::Tensor& h, const torch::Tensor& mask)
{
    auto xn = mask.defined() ? norm (h) * mask : norm (h);
    return h + conv (xn.transpose (1, 2)).transpose (1, 2);
}

DecoderLayerImpl::DecoderLayerImpl (const DenoiserConfig& c)
{
    const bool split = c.splitStylization;
    sa_block = register_module ("sa_block", SelfAttention (c.latent, c.heads, c.timeEmbed(), split));
    ca_block = register_module ("ca_block", CrossAttention (c.latent, c.heads, c.timeEmbed(), split));
    ffn = register_module ("ffn", FeedForward (c.latent, c.ffn, c.timeEmbed(), split));
    if (c.localKernel > 0)
        local_mix = register_module ("local_mix", LocalMix (c.latent, c.localKernel));
}

DenoiserImpl::DenoiserImpl (const DenoiserConfig& c) : config (c)
{
    config.validate();
    sequence_embedding = register_parameter ("sequence_embedding", torch::randn ({ c.numFrames, c.latent }));
    joint_embed = register_module ("joint_embed", nn::Linear (c.inputFeats, c.latent));
    proj = register_module ("proj", nn::Linear (c.musicFeats, c.musicFeats));
    linear = register_module ("linear", nn::Linear (c.musicFeats, c.timeEmbed()));
    time_embed = register_module ("time_embed", nn::Sequential (nn::Linear (c.latent, c.timeEmbed()), nn::SiLU(),
                                                                nn::Linear (c.timeEmbed(), c.timeEmbed())));
    temporal_decoder_blocks = register_module ("temporal_decoder_blocks", nn::ModuleList());
    for (int i = 0; i < c.layers; ++i)
    {
        layers.push_back (DecoderLayer (c));
        temporal_decoder_blocks->push_back (layers.back());
    }
    out = register_module ("out", zeroLinear (c.latent, c.inputFeats));
    if (c.contextFrames > 0)
        context_embed = register_module ("context_embed", zeroLinear (c.inputFeats + 1, c.latent));
}

MusicCondition DenoiserImpl::conditionFrom (const torch::Tensor& m)
{
    MusicCondition c;
    c.frames = static_cast<int> (m.size (1));
    c.emb = linear (proj (m));
    auto xf = linear (m);
    for (auto& layer : layers)
        c.crossContext.push_back (layer->ca_block->context (xf));
    if (! config.splitStylization)
        return c;
    const bool fused = prepareFusedEmb();
    const auto act = torch::silu (c.emb);
    for (size_t i = 0; i < layers.size(); ++i) // fused: the layer's 3 music Linears as one product, kept whole
        c.style.push_back (fused ? torch::addmm (fusedMusicBiases[i], act.reshape ({ -1, act.size (-1) }),
                                                 fusedMusicWeights[i])
                                       .view ({ act.size (0), act.size (1), -1 })
                                 : torch::cat (stylizationParams (act, {}, i, false, true), -1));
    return c;
}

MusicCondition DenoiserImpl::encode (const torch::Tensor& features)
{
    check (features.dim() == 3 && features.size (2) == config.musicFeats,
           "denoiser: music features must be (B, T, " + std::to_string (config.musicFeats) + "), got "
               + c10::str (features.sizes()));
    return conditionFrom (features);
}

MusicCondition DenoiserImpl::unconditional (int64_t batch)
{
    auto c = conditionFrom (torch::zeros ({ batch, 1, config.musicFeats }));
    c.frames = 0;
    return c;
}

std::vector<nn::Linear> DenoiserImpl::embLinears (size_t layer, bool music) const
{
    const auto& l = layers[layer];
    if (music)
        return { l->sa_block->proj_out->musicLinear, l->ca_block->proj_out->musicLinear,
                 l->ffn->proj_out->musicLinear };
    return { l->sa_block->proj_out->embLinear, l->ca_block->proj_out->embLinear, l->ffn->proj_out->embLinear };
}

int64_t DenoiserImpl::embWeightsVersion() const
{
    int64_t v = 0;
    for (size_t i = 0; i < layers.size(); ++i)
        for (const bool music : { false, true })
            if (music <= config.splitStylization)
                for (const auto& l : embLinears (i, music))
                    v += static_cast<int64_t> (l->weight._version() + l->bias._version());
    return v;
}

void DenoiserImpl::fuseEmbWeights()
{
    fusedEmbWeights.clear();
    fusedEmbBiases.clear();
    fusedEmbWeights16.clear();
    fusedEmbBiases16.clear();
    fusedMusicWeights.clear();
    fusedMusicBiases.clear();
    const auto fuse = [] (const std::vector<nn::Linear>& linears, std::vector<torch::Tensor>& weights,
                          std::vector<torch::Tensor>& biases)
    {
        std::vector<torch::Tensor> w, b;
        for (const auto& l : linears)
        {
            w.push_back (l->weight);
            b.push_back (l->bias);
        }
        weights.push_back (torch::cat (w, 0).t().contiguous());
        biases.push_back (torch::cat (b, 0));
    };
    for (size_t i = 0; i < layers.size(); ++i)
    {
        fuse (embLinears (i), fusedEmbWeights, fusedEmbBiases);
        fusedEmbWeights16.push_back (fusedEmbWeights.back().to (torch::kBFloat16));
        fusedEmbBiases16.push_back (fusedEmbBiases.back().to (torch::kBFloat16));
        if (config.splitStylization)
            fuse (embLinears (i, true), fusedMusicWeights, fusedMusicBiases);
    }
    fusedVersion = embWeightsVersion();
}

bool DenoiserImpl::prepareFusedEmb()
{
    if (torch::GradMode::is_enabled())
        return false;
    if (fusedEmbWeights.size() != layers.size() || fusedVersion != embWeightsVersion())
        fuseEmbWeights();
    return true;
}

std::vector<torch::Tensor> DenoiserImpl::stylizationParams (const torch::Tensor& act, const torch::Tensor& act16,
                                                            size_t layer, bool fused, bool music)
{
    const auto rows = [&] (const torch::Tensor& a) { return a.reshape ({ -1, a.size (-1) }); };
    if (fused && act16.defined())
        return torch::addmm (fusedEmbBiases16[layer], rows (act16), fusedEmbWeights16[layer])
            .to (torch::kFloat32)
            .view ({ act.size (0), act.size (1), -1 })
            .chunk (3, -1);
    if (fused)
        return torch::addmm (fusedEmbBiases[layer], rows (act), fusedEmbWeights[layer])
            .view ({ act.size (0), act.size (1), -1 })
            .chunk (3, -1);
    std::vector<torch::Tensor> params;
    for (auto& l : embLinears (layer, music))
        params.push_back (l (act));
    return params;
}

torch::Tensor DenoiserImpl::forward (const torch::Tensor& x, const torch::Tensor& t, const MusicCondition& cond,
                                     const torch::Tensor& mask, const torch::Tensor& given)
{
    const auto frames = x.size (1);
    check (x.dim() == 3 && x.size (2) == config.inputFeats,
           "denoiser: x must be (B, T, 26), got " + c10::str (x.sizes()));
    check (frames <= config.numFrames, "denoiser: " + std::to_string (frames) + " frames exceed the position table of "
                                           + std::to_string (config.numFrames));
    check (cond.emb.size (1) == 1 || cond.emb.size (1) == frames,
           "denoiser: condition has " + std::to_string (cond.emb.size (1)) + " frames, motion has "
               + std::to_string (frames));
    check (t.dim() == 1 && t.size (0) == x.size (0), "denoiser: t must be (B)");
    const bool split = config.splitStylization;
    check (cond.style.size() == (split ? layers.size() : 0),
           "denoiser: the condition was not made by a denoiser of this stylization");
    const auto timeEmb = time_embed->forward (timestepEmbedding (t, config.latent)).unsqueeze (1);
    auto act = torch::silu (split ? timeEmb : timeEmb + cond.emb); // split: (B, 1, 512), the music's part is in cond
    auto h = joint_embed (x) + sequence_embedding.narrow (0, 0, frames).unsqueeze (0);
    if (context_embed)
    {
        check (! given.defined() || given.sizes() == at::IntArrayRef ({ x.size (0), frames, config.inputFeats + 1 }),
               "denoiser: given frames must be (B, T, " + std::to_string (config.inputFeats + 1) + "), got "
                   + (given.defined() ? c10::str (given.sizes()) : std::string()));
        h = h
            + (given.defined() ? context_embed (given) : context_embed->bias); // a Linear of nothing given is its bias
    }
    auto m = mask.defined() ? mask.to (h.dtype()).unsqueeze (-1) : torch::Tensor();
    const bool fused = prepareFusedEmb();
    const auto act16 = fused && bfloat16Stylization && act.size (1) > 1 ? act.to (torch::kBFloat16) : torch::Tensor();
    for (size_t i = 0; i < layers.size(); ++i)
    {
        auto styl = stylizationParams (act, act16, i,
                                       fused); // per layer: its (T, 6 D) product stays small and reused by malloc
        if (split)
        {
            const auto music = cond.style[i].chunk (3, -1);
            for (size_t k = 0; k < styl.size(); ++k)
                styl[k] = styl[k] + music[k];
        }
        h = layers[i]->sa_block (h, styl[0], m);
        h = layers[i]->ca_block (h, styl[1], cond.crossContext[i]);
        h = layers[i]->ffn (h, styl[2]);
        if (layers[i]->local_mix)
            h = layers[i]->local_mix (h, m);
    }
    return out (h);
}

bool DenoiserImpl::useBfloat16Stylization (bool wanted)
{
    bfloat16Stylization = wanted && nativeBfloat16() && out->weight.device().is_cpu();
    return bfloat16Stylization;
}

int64_t DenoiserImpl::parameterCount() const
{
    int64_t n = 0;
    for (const auto& p : parameters())
        if (p.requires_grad())
            n += p.numel();
    return n;
}

} // namespace ictus
