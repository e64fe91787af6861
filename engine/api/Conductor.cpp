#include "api/ConductorImpl.h"

#include "core/Error.h"
#include "diffusion/DiffusionCheckpoint.h"

#include <openssl/evp.h>

#include <cmath>
#include <fstream>
#include <algorithm>
#include <iomanip>
#include <sstream>

namespace ictus
{

std::string fileSha256 (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot be read");
    std::unique_ptr<EVP_MD_CTX, decltype (&EVP_MD_CTX_free)> ctx (EVP_MD_CTX_new(), EVP_MD_CTX_free);
    EVP_DigestInit_ex (ctx.get(), EVP_sha256(), nullptr);
    std::vector<char> buffer (1 << 16);
    while (in.read (buffer.data(), std::streamsize (buffer.size())) || in.gcount() > 0)
        EVP_DigestUpdate (ctx.get(), buffer.data(), size_t (in.gcount()));
    unsigned char digest[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    EVP_DigestFinal_ex (ctx.get(), digest, &n);
    std::ostringstream hex;
    for (unsigned int i = 0; i < n; ++i)
        hex << std::hex << std::setw (2) << std::setfill ('0') << int (digest[i]);
    return hex.str();
}

Motion toMotion (const torch::Tensor& xy)
{
    auto c = xy.to (torch::kFloat32).contiguous();
    Motion m;
    m.frames = static_cast<int> (c.size (0));
    m.xy.assign (c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    return m;
}

torch::Tensor fromMotion (const Motion& m)
{
    const size_t width = layout::joints * layout::coords;
    check (m.frames >= 0 && m.xy.size() == size_t (m.frames) * width,
           "motion: " + std::to_string (m.frames) + " frames need " + std::to_string (size_t (std::max (m.frames, 0)) * width)
               + " values, got " + std::to_string (m.xy.size()));
    for (float v : m.xy)
        check (std::isfinite (v), "motion: contains NaN or infinite values");
    if (m.frames == 0)
        return torch::zeros ({ 0, int64_t (width) });
    return torch::from_blob (const_cast<float*> (m.xy.data()), { m.frames, int64_t (width) }, torch::kFloat32).clone();
}

void checkMel (const MelFrames& mel)
{
    check (mel.frames > 0, "mel: empty (0 frames): there is no music to conduct");
    check (mel.values.size() == size_t (mel.frames) * layout::melBins,
           "mel: " + std::to_string (mel.frames) + " frames need " + std::to_string (size_t (mel.frames) * layout::melBins)
               + " values, got " + std::to_string (mel.values.size()));
    for (size_t i = 0; i < mel.values.size(); ++i)
        if (! std::isfinite (mel.values[i]))
            throw Error ("mel: NaN or infinite value at frame " + std::to_string (i / layout::melBins) + ", bin "
                         + std::to_string (i % layout::melBins));
    check (mel.frames >= MusicEncoderImpl::minFrames, "mel: " + std::to_string (mel.frames)
                                                          + " frames is too short (at least "
                                                          + std::to_string (MusicEncoderImpl::minFrames) + ")");
}

torch::Tensor fromMel (const MelFrames& mel)
{
    checkMel (mel);
    return torch::from_blob (const_cast<float*> (mel.values.data()), { mel.frames, layout::melBins }, torch::kFloat32).clone();
}

namespace
{
LongFormOptions longFormOptions (const GenerateOptions& g, const DiffusionModelConfig& config)
{
    check (g.guidance == 1.0f || config.guidanceTrained,
           "generate: this model was not trained with condition dropout, so guidance must be 1 (got "
               + std::to_string (g.guidance) + ")");
    const int longest = g.faithfulPositions ? config.denoiser.numFrames : config.maxWindow();
    check (g.windowFrames <= longest, "generate: window of " + std::to_string (g.windowFrames)
                                          + " frames is longer than the model's " + (g.faithfulPositions ? "position table" : "trained window")
                                          + " of " + std::to_string (longest));
    LongFormOptions o;
    o.sample.steps = g.steps;
    o.sample.spacing = g.trailing ? Spacing::trailing : Spacing::evenly;
    o.sample.eta = g.eta;
    o.sample.guidance = g.guidance;
    o.sample.guidanceLow = g.guidanceLow;
    o.sample.guidanceHigh = g.guidanceHigh;
    o.holdFraming = g.holdFraming;
    for (float m : config.motionMean)
        o.sample.imageOffset.push_back (float (m / config.motionScale));
    o.window = g.windowFrames > 0 ? g.windowFrames : longest;
    o.overlap = g.overlapFrames;
    o.frames = g.untilFrame;
    o.seed = g.seed;
    return o;
}
} // namespace

std::unique_ptr<Conductor> makeConductor (DiffusionModel model, const std::string& id, const std::string& hash,
                                          MusicFeaturizer featurizer)
{
    auto impl = std::make_unique<Conductor::Impl>();
    model->eval();
    impl->featurizer = featurizer ? featurizer : model->featurizer();
    impl->model = std::move (model);
    impl->id = id;
    impl->hash = hash;
    return std::make_unique<Conductor> (std::move (impl));
}

std::unique_ptr<Conductor> Conductor::load (const std::string& path)
{
    const auto hash = fileSha256 (path);
    const auto name = path.substr (path.find_last_of ('/') + 1);
    if (isZipFile (path))
        return makeConductor (importReferenceDiffusion (path), "diffusion-conductor:" + name, hash);
    auto checkpoint = loadCheckpoint (path, diffusionKind);
    const auto id = checkpoint.metadata.value ("name", std::string());
    return makeConductor (diffusionModelFrom (checkpoint), id.empty() ? std::string (diffusionKind) + ":" + name : id, hash);
}

Conductor::Conductor (std::unique_ptr<Impl> i) : impl (std::move (i)) {}

Conductor::~Conductor() = default;

std::string Conductor::modelId() const
{
    return impl->id;
}

std::string Conductor::modelHash() const
{
    return impl->hash;
}

ConductorInfo Conductor::info() const
{
    return { impl->id, impl->hash, impl->model->config.maxWindow(), impl->model->config.guidanceTrained,
             impl->model->config.beatPhase };
}

int Conductor::motionFramesFor (int melFrames)
{
    return melFrames <= 0 ? 0 : (melFrames + 2) / 3;
}

Motion Conductor::generate (const MelFrames& mel, const GenerateOptions& options, const GenerateProgress& progress,
                            const std::atomic<bool>* cancel)
{
    return extend (Motion(), mel, options, progress, cancel);
}

Motion Conductor::extend (const Motion& sofar, const MelFrames& melSoFar, const GenerateOptions& options,
                          const GenerateProgress& progress, const std::atomic<bool>* cancel, BeatGrid* followed)
{
    std::lock_guard<std::mutex> lock (impl->mutex);
    auto mel = fromMel (melSoFar);
    auto past = impl->model->normalizeMotion (fromMotion (sofar));
    auto o = longFormOptions (options, impl->model->config);
    impl->model->denoiser->useBfloat16Stylization (options.bfloat16);
    auto xy = generateLongForm (impl->model->denoiser, impl->model->diffusion, impl->featurizer, mel, past, o,
                                { progress, cancel }, impl->model->pieceFeatures (melSoFar, sofar.frames - o.window, options.beats, followed));
    auto out = toMotion (impl->model->denormalizeMotion (xy));
    std::copy (sofar.xy.begin(), sofar.xy.end(), out.xy.begin()); // the past exactly, not through a float round trip
    return out;
}

BeatGrid Conductor::followedBeats (const MelFrames& mel, const GenerateOptions& options) const
{
    std::lock_guard<std::mutex> lock (impl->mutex);
    if (! impl->model->config.beatPhase)
        return {};
    checkMel (mel);
    return impl->model->findBeats (mel.values.data(), mel.frames, options.beats);
}

} // namespace ictus
