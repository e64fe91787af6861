#include "diffusion/DiffusionModel.h"

#include "core/Error.h"
#include "metrics/BeatPhase.h"
#include "models/TorchArchive.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace ictus
{
namespace
{
/** (ceil(frames / 3), 3): the beat phase of a row-major mel of `frames` x 128, tracked from motion frame `first`
    on (rows before it 0). */
torch::Tensor beatPhaseRows (const float* mel, int frames, int first)
{
    const int total = (frames + 2) / 3;
    auto values = beatPhaseFeatures (mel + std::ptrdiff_t (first) * 3 * layout::melBins, frames - 3 * first);
    auto out = torch::zeros ({ total, beatPhaseWidth });
    out.narrow (0, first, total - first).copy_ (torch::from_blob (values.data(), { total - first, beatPhaseWidth }));
    return out;
}
} // namespace

nlohmann::json DiffusionModelConfig::toJson() const
{
    return { { "denoiser", denoiser.toJson() },
             { "diffusion_steps", diffusionSteps },
             { "prediction", prediction == Prediction::x0 ? "x0" : "epsilon" },
             { "trained_frames", trainedFrames },
             { "guidance_trained", guidanceTrained },
             { "beat_phase", beatPhase },
             { "motion_mean", motionMean },
             { "motion_scale", motionScale } };
}

DiffusionModelConfig DiffusionModelConfig::fromJson (const nlohmann::json& j)
{
    DiffusionModelConfig c;
    c.denoiser = DenoiserConfig::fromJson (j.at ("denoiser"));
    c.diffusionSteps = j.value ("diffusion_steps", c.diffusionSteps);
    const auto p = j.value ("prediction", std::string ("x0"));
    check (p == "x0" || p == "epsilon", "diffusion config: prediction must be x0 or epsilon, got " + p);
    c.prediction = p == "x0" ? Prediction::x0 : Prediction::epsilon;
    c.trainedFrames = j.value ("trained_frames", c.trainedFrames);
    c.guidanceTrained = j.value ("guidance_trained", c.guidanceTrained);
    c.beatPhase = j.value ("beat_phase", c.beatPhase);
    const int features = musicFeatureWidth + (c.beatPhase ? beatPhaseWidth : 0);
    check (c.denoiser.musicFeats == features, "diffusion config: music_feats must be " + std::to_string (features)
                                                  + (c.beatPhase ? " with" : " without") + " beat_phase, got "
                                                  + std::to_string (c.denoiser.musicFeats));
    c.motionMean = j.value ("motion_mean", c.motionMean);
    c.motionScale = j.value ("motion_scale", c.motionScale);
    check (c.motionMean.empty() || c.motionMean.size() == std::size_t (c.denoiser.inputFeats),
           "diffusion config: motion_mean must have " + std::to_string (c.denoiser.inputFeats) + " values");
    check (c.motionScale > 0.0 && std::isfinite (c.motionScale), "diffusion config: motion_scale must be positive");
    check (c.trainedFrames >= 2, "diffusion config: trained_frames must be at least 2");
    return c;
}

DiffusionModelImpl::DiffusionModelImpl (const DiffusionModelConfig& c)
    : config (c), diffusion (c.diffusionSteps, c.prediction)
{
    music_encoder = register_module ("music_encoder", MusicEncoder());
    denoiser = register_module ("denoiser", Denoiser (c.denoiser));
    for (auto& p : music_encoder->parameters())
        p.set_requires_grad (false);
}

torch::Tensor DiffusionModelImpl::encoderFeatures (const torch::Tensor& mel, bool batchNormTrainMode)
{
    torch::NoGradGuard noGrad;
    const bool was = music_encoder->is_training();
    music_encoder->train (batchNormTrainMode);
    auto f = music_encoder->forward (mel);
    music_encoder->train (was);
    return f;
}

torch::Tensor DiffusionModelImpl::musicFeatures (const torch::Tensor& mel, bool batchNormTrainMode)
{
    auto f = encoderFeatures (mel, batchNormTrainMode);
    if (! config.beatPhase || mel.size (1) == 0)
        return f;
    std::vector<torch::Tensor> phases;
    for (int64_t b = 0; b < mel.size (0); ++b)
    {
        const auto row = mel[b].to (torch::kFloat32).contiguous();
        phases.push_back (beatPhaseRows (row.data_ptr<float>(), int (row.size (0)), 0));
    }
    return torch::cat ({ f, torch::stack (phases).to (f.dtype()) }, 2);
}

MusicFeaturizer DiffusionModelImpl::featurizer()
{
    return [this] (const torch::Tensor& mel) { return encoderFeatures (mel, false); };
}

torch::Tensor DiffusionModelImpl::pieceFeatures (const MelFrames& mel, int fromFrame) const
{
    if (! config.beatPhase)
        return {};
    const int first = std::clamp (fromFrame - trackingContext, 0, mel.frames / 3);
    return beatPhaseRows (mel.values.data(), mel.frames, first);
}

torch::Tensor DiffusionModelImpl::normalizeMotion (const torch::Tensor& x) const
{
    if (config.motionMean.empty() || ! x.defined())
        return x;
    const auto mean = torch::tensor (config.motionMean, x.options());
    return (x - mean) / config.motionScale;
}

torch::Tensor DiffusionModelImpl::denormalizeMotion (const torch::Tensor& x) const
{
    if (config.motionMean.empty() || ! x.defined())
        return x;
    const auto mean = torch::tensor (config.motionMean, x.options());
    return x * config.motionScale + mean;
}

std::pair<std::vector<float>, double> motionStatistics (const ConductorDataset& data)
{
    constexpr std::size_t width = layout::joints * 2;
    std::vector<double> sum (width, 0.0), squares (width, 0.0);
    double count = 0.0;
    for (int i = 0; i < data.size(); ++i)
    {
        const auto m = data.readMotion (i);
        for (std::size_t k = 0; k < m.xy.size(); ++k)
            sum[k % width] += m.xy[k], squares[k % width] += double (m.xy[k]) * m.xy[k];
        count += m.frames;
    }
    check (count > 1, data.folder() + ": no motion to take statistics of");
    std::vector<float> mean (width);
    double variance = 0.0;
    for (std::size_t j = 0; j < width; ++j)
    {
        mean[j] = float (sum[j] / count);
        variance += std::max (0.0, squares[j] / count - (sum[j] / count) * (sum[j] / count)) / double (width);
    }
    check (variance > 0.0, data.folder() + ": the motion does not move");
    return { mean, std::sqrt (variance) };
}

std::vector<torch::Tensor> DiffusionModelImpl::trainableParameters()
{
    return denoiser->parameters();
}

LossTerms trainingStep (DiffusionModel& model, const torch::Tensor& mel, const torch::Tensor& x0,
                        const TrainingStepOptions& options, torch::Generator& gen)
{
    check (mel.dim() == 3 && x0.dim() == 3 && (mel.size (1) + 2) / 3 == x0.size (1),
           "training step: mel " + c10::str (mel.sizes()) + " must be (B, 3T, 128) for motion " + c10::str (x0.sizes()));
    return trainingStepFromFeatures (model, model->musicFeatures (mel, options.switches.faithfulEncoderBatchNorm), x0, options, gen);
}

LossTerms trainingStepFromFeatures (DiffusionModel& model, const torch::Tensor& features, const torch::Tensor& x0,
                                    const TrainingStepOptions& options, torch::Generator& gen)
{
    if (model->config.motionMean.empty())
        return trainingStep (model->denoiser, model->diffusion, x0, features, options, gen);
    auto o = options;
    if (options.motionFeatures)
        o.motionFeatures = [&] (const torch::Tensor& x) { return options.motionFeatures (model->denormalizeMotion (x)); };
    return trainingStep (model->denoiser, model->diffusion, model->normalizeMotion (x0), features, o, gen);
}

namespace
{
std::string stripModule (const std::string& key)
{
    return key.rfind ("module.", 0) == 0 ? key.substr (7) : key;
}

std::string ourName (const std::string& referenceKey)
{
    const auto k = stripModule (referenceKey);
    return k.rfind ("music_encoder.", 0) == 0 ? k : "denoiser." + k;
}

std::string shapeText (const torch::Tensor& t)
{
    return c10::str (t.sizes());
}
} // namespace

void loadReferenceStateDict (DiffusionModel& model, const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                             const std::string& source)
{
    std::map<std::string, torch::Tensor> ours;
    for (auto& p : model->named_parameters())
        ours[p.key()] = p.value();
    for (auto& b : model->named_buffers())
        ours[b.key()] = b.value();
    std::set<std::string> loaded;
    torch::NoGradGuard noGrad;
    for (const auto& [key, value] : tensors)
    {
        const auto name = ourName (key);
        auto it = ours.find (name);
        if (it == ours.end())
            throw Error (source, "unexpected tensor '" + key + "' for a Diffusion-Conductor model");
        if (it->second.sizes() != value.sizes())
            throw Error (source, "tensor '" + key + "' has the wrong shape", shapeText (it->second), shapeText (value));
        it->second.copy_ (value.to (it->second.scalar_type()));
        loaded.insert (name);
    }
    for (const auto& [name, value] : ours)
        if (! loaded.count (name))
            throw Error (source, "missing tensor '" + name + "' (as reference key without the denoiser. prefix)");
}

DiffusionModelConfig referenceConfigFromTensors (const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                                                 const std::string& source)
{
    std::map<std::string, torch::Tensor> byKey;
    for (const auto& [k, v] : tensors)
        byKey[stripModule (k)] = v;
    auto get = [&] (const std::string& k) -> const torch::Tensor&
    {
        auto it = byKey.find (k);
        if (it == byKey.end())
            throw Error (source, "not a Diffusion-Conductor checkpoint: no '" + k + "'");
        return it->second;
    };
    DiffusionModelConfig c;
    const auto& table = get ("sequence_embedding");
    c.denoiser.numFrames = static_cast<int> (table.size (0));
    c.denoiser.latent = static_cast<int> (table.size (1));
    c.denoiser.inputFeats = static_cast<int> (get ("joint_embed.weight").size (1));
    c.denoiser.musicFeats = static_cast<int> (get ("proj.weight").size (0));
    c.denoiser.ffn = static_cast<int> (get ("temporal_decoder_blocks.0.ffn.linear1.weight").size (0));
    int layers = 0;
    while (byKey.count ("temporal_decoder_blocks." + std::to_string (layers) + ".ffn.linear1.weight"))
        ++layers;
    c.denoiser.layers = layers;
    c.denoiser.validate();
    c.trainedFrames = std::min (c.denoiser.numFrames, 900);
    c.guidanceTrained = false;
    return c;
}

DiffusionModel importReferenceDiffusion (const std::string& path)
{
    const auto archive = readTorchArchive (path);
    auto tensors = archive.tensorsUnder ("encoder.");
    if (tensors.empty())
        tensors = archive.tensors;
    DiffusionModel model (referenceConfigFromTensors (tensors, path));
    loadReferenceStateDict (model, tensors, path);
    model->eval();
    return model;
}

} // namespace ictus
