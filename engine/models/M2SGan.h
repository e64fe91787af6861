#pragma once

#include "models/MusicEncoder.h"

#include <cstdint>
#include <vector>

namespace ictus
{

/** One TCN TemporalBlock (spec §9.1) with weight norm already folded: two reflect-padded dilated k5 convs, each
    followed by BN-ReLU, then AvgPool1d(3, 1, 1), the residual (1x1 `downsample` in block 0) and ReLU. */
class TemporalBlockImpl : public torch::nn::Module
{
public:
    /** A block from cin to 64 channels with dilation d. */
    TemporalBlockImpl (int64_t cin, int64_t cout, int64_t dilation);

    /** (B, cin, T) -> (B, cout, T); T must exceed 2 x dilation (reflect padding). */
    torch::Tensor forward (const torch::Tensor& x);

private:
    int64_t pad;
    torch::nn::Conv1d conv1 { nullptr }, conv2 { nullptr }, downsample { nullptr };
    torch::nn::BatchNorm1d bn1 { nullptr }, bn2 { nullptr };
};
TORCH_MODULE (TemporalBlock);

/** The M2S-GAN generator (VC models/Generator.py, spec §9.1): mel (B, 90L, 128) + noise (B, L, 8) -> motion
    (B, 30L, 13, 2) in [0, 1]. Names equal the reference keys after weight-norm folding: `music_encoder.*`,
    `noise_convTranspose.{0,2,4,6}.*`, `noise_BN.*`, `tcn.TCN.tcn.tcn.network.{0-5}.{conv1,bn1,conv2,bn2,downsample}.*`,
    `tcn.TCN.tcn.linear.*`, `tcn.fc.{0,2,4}.*`. */
class M2SGanGeneratorImpl : public torch::nn::Module
{
public:
    /** The fewest seconds a forward accepts: the dilation-32 block needs more than 64 motion frames. */
    static constexpr int64_t minSeconds = 3;

    /** Builds the generator with PyTorch's default initialisation. */
    M2SGanGeneratorImpl();

    /** mel (B, 90L, 128), noise (B, L, 8) -> motion (B, 30L, 13, 2). Throws ictus::Error on bad shapes. */
    torch::Tensor forward (const torch::Tensor& mel, const torch::Tensor& noise);

    MusicEncoder music_encoder { nullptr }; ///< spec §3.1 (its own weights, not M2SNet's)

private:
    torch::nn::Sequential noise_convTranspose { nullptr };
    torch::nn::BatchNorm1d noise_BN { nullptr };
    std::vector<TemporalBlock> blocks;
    torch::nn::Linear tcnLinear { nullptr };
    torch::nn::Sequential fc { nullptr };
};
TORCH_MODULE (M2SGanGenerator);

/** How a whole piece is cut into generator calls (spec §9.3). */
struct PieceGeneration
{
    bool faithful = false; ///< true: the reference test_unseen (60 s chunks, tail < 5 s left zeros, at most 60 chunks)
    uint64_t seed = 0;     ///< seeds the per-chunk noise
};

/** Generates a whole piece from mel (Tm, 128) in independent 60 s chunks. Faithful: int(Tm/3)+1 frames, a partial
    last chunk cut to whole seconds and skipped below 5 s (zeros). Fixed (default): ceil(Tm/3) frames, the last
    partial chunk generated from the final (up to) 60 s window ending at the piece's end (silence-padded to a whole
    second, and to 5 s for very short pieces), so no frame is left at zero. Runs under InferenceMode, in eval mode. */
torch::Tensor generatePiece (M2SGanGenerator& generator, const torch::Tensor& mel, const PieceGeneration& options = {});

} // namespace ictus
