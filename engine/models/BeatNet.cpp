#include "models/BeatNet.h"

#include "ictus/Error.h"
#include "ictus/Types.h"
#include "models/ConfigJson.h"

#include <cmath>

namespace ictus
{
namespace
{
constexpr int melBins = layout::melBins, melPerFrame = layout::melPerMotion;

/** (B, Tm, 128) -> (B, 768, ceil(Tm / 3)): each motion frame's three mel rows and their positive differences to
    the row before (spectral flux, the onset cue), the last row repeated to fill the final frame. */
torch::Tensor frontEnd (const torch::Tensor& mel)
{
    const auto frames = (mel.size (1) + melPerFrame - 1) / melPerFrame;
    auto padded = mel;
    if (const auto missing = frames * melPerFrame - mel.size (1); missing > 0)
        padded =
            torch::cat ({ mel, mel.narrow (1, mel.size (1) - 1, 1).expand ({ mel.size (0), missing, melBins }) }, 1);
    auto flux =
        torch::relu (padded - torch::cat ({ padded.narrow (1, 0, 1), padded.narrow (1, 0, padded.size (1) - 1) }, 1));
    auto stacked = torch::cat ({ padded, flux }, 2).reshape ({ mel.size (0), frames, 2 * melPerFrame * melBins });
    return stacked.transpose (1, 2);
}
} // namespace

nlohmann::json BeatNetConfig::toJson() const
{
    return { { "channels", channels },
             { "layers", layers },
             { "kernel", kernel },
             { "dropout", dropout },
             { "decoder_preferred_bpm", decoderPreferredBpm } };
}

BeatNetConfig BeatNetConfig::fromJson (const nlohmann::json& j)
{
    BeatNetConfig c;
    try
    {
        c.channels = configInt (j, "channels", c.channels, "beat net config");
        c.layers = configInt (j, "layers", c.layers, "beat net config");
        c.kernel = configInt (j, "kernel", c.kernel, "beat net config");
        c.dropout = j.value ("dropout", c.dropout);
        c.decoderPreferredBpm = j.value ("decoder_preferred_bpm", c.decoderPreferredBpm);
    }
    catch (const nlohmann::json::exception& e)
    {
        throw Error (std::string ("beat net config: ") + e.what());
    }
    check (c.channels > 0 && c.channels <= 4096 && c.layers > 0 && c.layers <= 16 && c.kernel > 0 && c.kernel <= 63
               && c.kernel % 2 == 1,
           "beat net: channels (1..4096), layers (1..16) and an odd kernel (1..63), got " + c.toJson().dump());
    check (c.decoderPreferredBpm >= 30.0 && c.decoderPreferredBpm <= 300.0,
           "beat net: decoder_preferred_bpm must be in 30..300, got " + c.toJson().dump());
    return c;
}

BeatNetImpl::BeatNetImpl (const BeatNetConfig& c) : config (c)
{
    input = register_module ("input",
                             torch::nn::Conv1d (torch::nn::Conv1dOptions (2 * melPerFrame * melBins, c.channels, 1)));
    layers = register_module ("layers", torch::nn::ModuleList());
    for (int i = 0; i < c.layers; ++i)
    {
        const int dilation = 1 << i;
        layers->push_back (torch::nn::Conv1d (torch::nn::Conv1dOptions (c.channels, c.channels, c.kernel)
                                                  .dilation (dilation)
                                                  .padding (dilation * (c.kernel - 1) / 2)));
    }
    output = register_module ("output", torch::nn::Conv1d (torch::nn::Conv1dOptions (c.channels, 2, 1)));
}

torch::Tensor BeatNetImpl::forward (const torch::Tensor& mel)
{
    check (mel.dim() == 3 && mel.size (2) == melBins && mel.size (1) > 0,
           "beat net: mel must be (batch, frames > 0, 128), got " + std::string (c10::str (mel.sizes())));
    auto x = torch::elu (input (frontEnd (mel)));
    for (const auto& layer : *layers)
        x = x
            + torch::dropout (torch::elu (layer->as<torch::nn::Conv1d>()->forward (x)), config.dropout, is_training());
    return output (x).transpose (1, 2);
}

BeatActivations BeatNetImpl::activations (const float* mel, int frames)
{
    const bool wasTraining = is_training();
    eval();
    torch::NoGradGuard noGrad;
    BeatActivations out;
    const int total = (std::max (frames, 0) + melPerFrame - 1) / melPerFrame,
              halo = receptiveRadius() + 1; // + the flux's row before
    for (int first = 0; first < total; first += chunkFrames)
    {
        const int from = std::max (0, first - halo), to = std::min (total, first + chunkFrames + halo);
        const int melFrom = from * melPerFrame, melTo = std::min (frames, to * melPerFrame);
        const auto rows = torch::from_blob (const_cast<float*> (mel) + std::ptrdiff_t (melFrom) * melBins,
                                            { 1, melTo - melFrom, melBins }, torch::kFloat32);
        const auto both =
            torch::sigmoid (forward (rows)[0]).narrow (0, first - from, std::min (chunkFrames, total - first));
        for (auto [channel, into] : { std::pair { 0, &out.beat }, std::pair { 1, &out.downbeat } })
        {
            const auto values = both.select (1, channel).contiguous();
            into->insert (into->end(), values.data_ptr<float>(), values.data_ptr<float>() + values.numel());
        }
    }
    train (wasTraining);
    return out;
}

int BeatNetImpl::receptiveRadius() const
{
    return ((1 << config.layers) - 1) * (config.kernel - 1) / 2;
}

torch::Tensor beatTargets (const std::vector<double>& beatSeconds, const std::vector<double>& downbeatSeconds,
                           int frames)
{
    auto targets = torch::zeros ({ frames, 2 });
    auto t = targets.accessor<float, 2>();
    const std::vector<double>* events[] = { &beatSeconds, &downbeatSeconds };
    for (int channel = 0; channel < 2; ++channel)
        for (double seconds : *events[channel])
        {
            const int frame = int (std::lround (seconds * layout::motionFps));
            for (int f = frame - 1; f <= frame + 1; ++f)
                if (f >= 0 && f < frames)
                    t[f][channel] = std::max (t[f][channel], f == frame ? 1.0f : 0.5f);
        }
    return targets;
}

torch::Tensor beatLoss (const torch::Tensor& logits, const torch::Tensor& targets)
{
    check (logits.sizes() == targets.sizes() && logits.dim() == 3 && logits.size (2) == 2,
           "beat loss: logits " + std::string (c10::str (logits.sizes())) + " and targets "
               + std::string (c10::str (targets.sizes())) + " must both be (B, T, 2)");
    return torch::binary_cross_entropy_with_logits (logits, targets);
}

} // namespace ictus
