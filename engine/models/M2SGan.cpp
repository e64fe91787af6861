#include "models/M2SGan.h"

#include "ictus/Error.h"
#include "ictus/Types.h"

#include <ATen/CPUGeneratorImpl.h>

namespace ictus
{

namespace
{
/** A module that only holds one named child, to reproduce the reference's nesting of names. */
struct HolderImpl : torch::nn::Module
{
    HolderImpl (const std::string& name, std::shared_ptr<torch::nn::Module> child)
    {
        register_module (name, std::move (child));
    }
};

std::shared_ptr<torch::nn::Module> hold (const std::string& name, std::shared_ptr<torch::nn::Module> child)
{
    return std::make_shared<HolderImpl> (name, std::move (child));
}

/** A module whose children are registered by the caller (two named children, as PoseDecoderTCN and TCN have). */
struct HolderPairImpl : torch::nn::Module
{
};

torch::nn::ConvTranspose1d convT (int64_t cin, int64_t cout, int64_t k, int64_t s, int64_t p)
{
    return torch::nn::ConvTranspose1d (torch::nn::ConvTranspose1dOptions (cin, cout, k).stride (s).padding (p));
}

constexpr int64_t chunkSeconds = 60;
constexpr int64_t melPerSecond = layout::melFps;
constexpr int64_t motionPerSecond = layout::motionFps;
} // namespace

TemporalBlockImpl::TemporalBlockImpl (int64_t cin, int64_t cout, int64_t dilation) : pad (2 * dilation)
{
    // Reference: padding 4d (reflect) then a chomp of 2d from each side; identical to a reflect pad of 2d.
    auto conv = [dilation] (int64_t in, int64_t out)
    { return torch::nn::Conv1d (torch::nn::Conv1dOptions (in, out, 5).dilation (dilation)); };
    conv1 = register_module ("conv1", conv (cin, cout));
    bn1 = register_module ("bn1", torch::nn::BatchNorm1d (cout));
    conv2 = register_module ("conv2", conv (cout, cout));
    bn2 = register_module ("bn2", torch::nn::BatchNorm1d (cout));
    if (cin != cout)
        downsample = register_module ("downsample", torch::nn::Conv1d (torch::nn::Conv1dOptions (cin, cout, 1)));
}

torch::Tensor TemporalBlockImpl::forward (const torch::Tensor& x)
{
    namespace F = torch::nn::functional;
    const auto reflect = F::PadFuncOptions ({ pad, pad }).mode (torch::kReflect);
    auto y = torch::relu (bn1->forward (conv1->forward (F::pad (x, reflect))));
    y = torch::relu (bn2->forward (conv2->forward (F::pad (y, reflect))));
    y = F::avg_pool1d (y, F::AvgPool1dFuncOptions (3).stride (1).padding (1).count_include_pad (true));
    return torch::relu (y + (downsample ? downsample->forward (x) : x));
}

M2SGanGeneratorImpl::M2SGanGeneratorImpl()
{
    music_encoder = register_module ("music_encoder", MusicEncoder());
    auto network = torch::nn::ModuleList();
    for (int64_t i = 0; i < 6; ++i)
    {
        blocks.push_back (TemporalBlock (i == 0 ? 128 : 64, 64, int64_t (1) << i));
        network->push_back (blocks.back());
    }
    tcnLinear = torch::nn::Linear (64, 64);
    auto temporalConvNet = hold ("network", network.ptr());
    auto tcnWrapper = std::make_shared<HolderPairImpl>();
    tcnWrapper->register_module ("tcn", temporalConvNet);
    tcnWrapper->register_module ("linear", tcnLinear.ptr());
    fc = torch::nn::Sequential (torch::nn::Linear (64, 64), torch::nn::ReLU(), torch::nn::Linear (64, 64),
                                torch::nn::ReLU(), torch::nn::Linear (64, 26), torch::nn::Sigmoid());
    auto poseDecoder = std::make_shared<HolderPairImpl>();
    poseDecoder->register_module ("TCN", hold ("tcn", tcnWrapper));
    poseDecoder->register_module ("fc", fc.ptr());
    register_module ("tcn", poseDecoder);
    noise_convTranspose = register_module (
        "noise_convTranspose",
        torch::nn::Sequential (convT (8, 16, 3, 1, 1), torch::nn::ReLU(), convT (16, 16, 11, 5, 3), torch::nn::ReLU(),
                               convT (16, 32, 5, 3, 1), torch::nn::ReLU(), convT (32, 64, 6, 2, 2), torch::nn::ReLU()));
    noise_BN = register_module ("noise_BN", torch::nn::BatchNorm1d (64));
}

torch::Tensor M2SGanGeneratorImpl::forward (const torch::Tensor& mel, const torch::Tensor& noise)
{
    const bool ok = mel.dim() == 3 && noise.dim() == 3 && noise.size (2) == 8 && mel.size (0) == noise.size (0)
                    && mel.size (1) == melPerSecond * noise.size (1) && noise.size (1) >= minSeconds;
    if (! ok)
        throw Error ("M2SGanGenerator", "bad input shapes", "mel (B, 90L, 128) and noise (B, L >= 3, 8)",
                     std::string (c10::str (mel.sizes(), " and ", noise.sizes())));
    const auto music = music_encoder->forward (mel); // (B, 30L, 64)
    const auto noiseFeatures =
        noise_BN->forward (noise_convTranspose->forward (noise.transpose (1, 2)));       // (B, 64, 30L)
    auto x = torch::cat ({ music, noiseFeatures.transpose (1, 2) }, 2).transpose (1, 2); // (B, 128, 30L)
    for (auto& block : blocks)
        x = block->forward (x);
    const auto y = fc->forward (tcnLinear->forward (x.transpose (1, 2)));
    return y.reshape ({ y.size (0), y.size (1), layout::joints, layout::coords });
}

namespace
{
torch::Tensor chunk (M2SGanGenerator& g, const torch::Tensor& mel, int64_t begin, int64_t frames, at::Generator& rng)
{
    const auto noise = torch::randn ({ 1, frames / melPerSecond, 8 }, rng);
    return g->forward (mel.slice (0, begin, begin + frames).unsqueeze (0), noise)[0];
}

torch::Tensor faithfulPiece (M2SGanGenerator& g, const torch::Tensor& mel, at::Generator& rng)
{
    const auto total = mel.size (0);
    auto motion = torch::zeros ({ total / 3 + 1, layout::joints, layout::coords });
    const int64_t chunkMel = chunkSeconds * melPerSecond;
    for (int64_t k = 0; k < 60 && k * chunkMel < total; ++k)
    {
        const auto begin = k * chunkMel;
        auto frames = std::min (chunkMel, total - begin);
        frames -= frames % melPerSecond;
        if (frames < 5 * melPerSecond)
            continue;
        motion.slice (0, begin / 3, begin / 3 + frames / 3).copy_ (chunk (g, mel, begin, frames, rng));
    }
    return motion;
}

torch::Tensor fixedPiece (M2SGanGenerator& g, const torch::Tensor& mel, at::Generator& rng)
{
    const auto total = mel.size (0);
    const int64_t chunkMel = chunkSeconds * melPerSecond;
    const auto seconds = std::max<int64_t> ((total + melPerSecond - 1) / melPerSecond, 5);
    const auto padded = torch::constant_pad_nd (mel, { 0, 0, 0, seconds * melPerSecond - total }); // silence
    auto motion = torch::zeros ({ seconds * motionPerSecond, layout::joints, layout::coords });
    int64_t done = 0;
    for (; done + chunkMel <= padded.size (0); done += chunkMel)
        motion.slice (0, done / 3, (done + chunkMel) / 3).copy_ (chunk (g, padded, done, chunkMel, rng));
    if (done < padded.size (0))
    {
        const auto begin = std::max<int64_t> (0, padded.size (0) - chunkMel);
        const auto tail = chunk (g, padded, begin, padded.size (0) - begin, rng);
        motion.slice (0, done / 3).copy_ (tail.slice (0, (done - begin) / 3));
    }
    return motion.slice (0, 0, (total + 2) / 3).contiguous();
}
} // namespace

torch::Tensor generatePiece (M2SGanGenerator& generator, const torch::Tensor& mel, const PieceGeneration& options)
{
    if (mel.dim() != 2 || mel.size (1) != layout::melBins || mel.size (0) < 1)
        throw Error ("generatePiece", "bad mel shape", "(Tm, 128)", std::string (c10::str (mel.sizes())));
    c10::InferenceMode inference;
    if (generator->is_training())
        generator->eval();
    auto rng = at::detail::createCPUGenerator (options.seed);
    const auto input = mel.to (torch::kFloat).contiguous();
    return options.faithful ? faithfulPiece (generator, input, rng) : fixedPiece (generator, input, rng);
}

} // namespace ictus
