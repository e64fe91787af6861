#pragma once

// A small beat and downbeat network: a dilated temporal convolution network over the mel at the motion rate, in
// the spirit of the TCN beat trackers of Davies and Boeck (2019), trained on the synthetic data's true beats. Its
// activations, decoded by beats/BeatDecoder, tell a beat-phase diffusion model where the beat is; librosa's
// tracker (one tempo per piece) found the conducted tempo in 3 of 15 synthetic test clips.

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <vector>

namespace ictus
{

/** The size of a BeatNet. */
struct BeatNetConfig
{
    int channels = 32;    ///< width of every temporal layer
    int layers = 7;       ///< residual dilated layers, dilations 1, 2, 4, ...: 7 layers of kernel 5 see +-8.5 s
    int kernel = 5;       ///< temporal kernel (odd)
    double dropout = 0.1; ///< dropout after every layer while training
    double decoderPreferredBpm = 100.0; ///< the centre of the tempo prior its beats are decoded with
                                        ///< (BeatDecoderOptions::preferredBpm): where its activations put the level

    nlohmann::json toJson() const;
    static BeatNetConfig fromJson (const nlohmann::json& json);
};

/** Per motion frame, the probability that a beat and that a downbeat falls on it. */
struct BeatActivations
{
    std::vector<float> beat, downbeat;
};

/** Beat and downbeat activations per motion frame (30 Hz) of a 90 Hz 128-bin mel in [0, 1]. */
class BeatNetImpl : public torch::nn::Module
{
public:
    /** Builds the network with PyTorch's default initialisation. */
    explicit BeatNetImpl (const BeatNetConfig& config = {});

    /** (B, Tm, 128) mel -> (B, ceil(Tm / 3), 2) logits of "a beat is at this frame" and "a downbeat is". */
    torch::Tensor forward (const torch::Tensor& mel);

    /** The activations (sigmoid, ceil(frames / 3) values each) of `frames` row-major mel rows, in eval mode without
        gradient (the module's mode is restored after); in chunks of chunkFrames. */
    BeatActivations activations (const float* mel, int frames);

    /** Frames of context on each side that reach one output frame (254 for the default size). */
    int receptiveRadius() const;

    /** Motion frames per pass of activations (long pieces go in pieces with receptiveRadius + 1 context: the same
        values as one pass, bounded memory). */
    static constexpr int chunkFrames = 4096;

    /** The configuration the network was built with. */
    const BeatNetConfig config;

private:
    torch::nn::Conv1d input { nullptr }, output { nullptr };
    torch::nn::ModuleList layers;
};
TORCH_MODULE (BeatNet);

/** The per-frame targets of one clip at the motion rate (frames x 2: beat, downbeat): 1 on the frame nearest each
    event, 0.5 on its neighbours (the widening of Boeck's beat trackers), 0 elsewhere. */
torch::Tensor beatTargets (const std::vector<double>& beatSeconds, const std::vector<double>& downbeatSeconds,
                           int frames);

/** The binary cross-entropy of BeatNet logits (B, T, 2) against beatTargets rows (B, T, 2), unweighted so that the
    activations stay probabilities, which the decoders' observation models take them for. */
torch::Tensor beatLoss (const torch::Tensor& logits, const torch::Tensor& targets);

} // namespace ictus
