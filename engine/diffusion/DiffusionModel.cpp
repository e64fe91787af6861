#include "diffusion/DiffusionModel.h"

#include "diffusion/Sampler.h"

#include "ictus/Error.h"
#include "data/BeatFile.h"
#include "beats/BeatDecoder.h"
#include "beats/BeatPhase.h"
#include "models/ConfigJson.h"
#include "models/TorchArchive.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace ictus
{

nlohmann::json DistilledSampling::toJson() const
{
    nlohmann::json j { { "timesteps", timesteps },
                       { "guidance", guidance },
                       { "teacher", teacher },
                       { "teacher_sha256", teacherSha256 } };
    if (guidanceLow != 0.0 || guidanceHigh != 1.0) // written only when not every step: other files read as before
        j["guidance_interval"] = { guidanceLow, guidanceHigh };
    if (! alwaysGuided.empty())
        j["always_guided"] = alwaysGuided;
    return j;
}

DistilledSampling DistilledSampling::fromJson (const nlohmann::json& j, int diffusionSteps)
{
    DistilledSampling d;
    check (j.is_object() && j.contains ("timesteps") && j["timesteps"].is_array(),
           "diffusion config: distilled needs its timesteps");
    for (const auto& t : j["timesteps"])
        d.timesteps.push_back (wholeNumber<int64_t> (t, "diffusion config: distilled.timesteps"));
    checkTimesteps (d.timesteps, diffusionSteps, "diffusion config: distilled");
    const double guidance = j.value ("guidance", double (d.guidance)); // as a double: a huge one cast to float is UB
    check (std::isfinite (guidance) && guidance >= 0.0 && guidance <= 20.0,
           "diffusion config: distilled.guidance must be in [0, 20]");
    d.guidance = float (guidance);
    d.teacher = j.value ("teacher", d.teacher);
    d.teacherSha256 = j.value ("teacher_sha256", d.teacherSha256);
    if (j.contains ("guidance_interval"))
    {
        const auto& v = j["guidance_interval"];
        check (v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number(),
               "diffusion config: distilled.guidance_interval must be [low, high]");
        d.guidanceLow = v[0].get<double>(), d.guidanceHigh = v[1].get<double>();
        check (d.guidanceLow >= 0.0 && d.guidanceLow <= d.guidanceHigh && d.guidanceHigh <= 1.0,
               "diffusion config: distilled.guidance_interval must lie in [0, 1] with low <= high");
    }
    if (j.contains ("always_guided"))
    {
        check (j["always_guided"].is_array(), "diffusion config: distilled.always_guided must be a list of keypoints");
        for (const auto& k : j["always_guided"])
            d.alwaysGuided.push_back (wholeNumber<int> (k, "diffusion config: distilled.always_guided"));
        checkGuidedKeypoints (d.alwaysGuided, "diffusion config: distilled");
    }
    return d;
}

nlohmann::json DiffusionModelConfig::toJson() const
{
    auto j = nlohmann::json { { "denoiser", denoiser.toJson() },
                              { "diffusion_steps", diffusionSteps },
                              { "prediction", prediction == Prediction::x0 ? "x0" : "epsilon" },
                              { "trained_frames", trainedFrames },
                              { "guidance_trained", guidanceTrained },
                              { "beat_phase", beatPhase },
                              { "bar_phase", barPhase },
                              { "beat_net", beatNet ? beatNet->toJson() : nlohmann::json() },
                              { "motion_mean", motionMean },
                              { "motion_scale", motionScale } };
    if (distilled) // absent otherwise: every other model's config reads as before
        j["distilled"] = distilled->toJson();
    return j;
}

DiffusionModelConfig DiffusionModelConfig::fromJson (const nlohmann::json& j)
{
    DiffusionModelConfig c;
    try
    {
        c.denoiser = DenoiserConfig::fromJson (j.at ("denoiser"));
        c.diffusionSteps = configInt (j, "diffusion_steps", c.diffusionSteps, "diffusion config");
        const auto p = j.value ("prediction", std::string ("x0"));
        check (p == "x0" || p == "epsilon", "diffusion config: prediction must be x0 or epsilon, got " + p);
        c.prediction = p == "x0" ? Prediction::x0 : Prediction::epsilon;
        c.trainedFrames = configInt (j, "trained_frames", c.trainedFrames, "diffusion config");
        c.guidanceTrained = j.value ("guidance_trained", c.guidanceTrained);
        c.beatPhase = j.value ("beat_phase", c.beatPhase);
        c.barPhase = j.value ("bar_phase", c.barPhase);
        if (j.contains ("beat_net") && j["beat_net"].is_object())
            c.beatNet = BeatNetConfig::fromJson (j["beat_net"]);
        c.motionMean = j.value ("motion_mean", c.motionMean);
        c.motionScale = j.value ("motion_scale", c.motionScale);
        if (j.contains ("distilled") && ! j["distilled"].is_null())
            c.distilled = DistilledSampling::fromJson (j["distilled"], c.diffusionSteps);
    }
    catch (const nlohmann::json::exception& e)
    {
        throw Error (std::string ("diffusion config: ") + e.what());
    }
    check (c.beatPhase || ! c.barPhase, "diffusion config: bar_phase needs beat_phase");
    check (c.denoiser.musicFeats == c.conditionWidth(),
           "diffusion config: music_feats must be " + std::to_string (c.conditionWidth()) + " (beat_phase "
               + (c.beatPhase ? "on" : "off") + ", bar_phase " + (c.barPhase ? "on" : "off") + "), got "
               + std::to_string (c.denoiser.musicFeats));
    check (c.motionMean.empty() || c.motionMean.size() == std::size_t (c.denoiser.inputFeats),
           "diffusion config: motion_mean must have " + std::to_string (c.denoiser.inputFeats) + " values");
    check (c.motionScale > 0.0 && std::isfinite (c.motionScale), "diffusion config: motion_scale must be positive");
    check (c.trainedFrames >= 2, "diffusion config: trained_frames must be at least 2");
    check (c.diffusionSteps >= 1 && c.diffusionSteps <= 100000,
           "diffusion config: diffusion_steps must be 1 to 100000, got " + std::to_string (c.diffusionSteps));
    return c;
}

DiffusionModelImpl::DiffusionModelImpl (const DiffusionModelConfig& c)
    : config (c), diffusion (c.diffusionSteps, c.prediction)
{
    music_encoder = register_module ("music_encoder", MusicEncoder());
    denoiser = register_module ("denoiser", Denoiser (c.denoiser));
    if (c.beatNet)
        beat_net = register_module ("beat_net", BeatNet (*c.beatNet));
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
    std::vector<torch::Tensor> rows;
    for (int64_t b = 0; b < mel.size (0); ++b)
    {
        const auto one = mel[b].to (torch::kFloat32).contiguous();
        rows.push_back (beatRows (findBeats (one.data_ptr<float>(), int (one.size (0))), int (f.size (1))));
    }
    return torch::cat ({ f, torch::stack (rows).to (f.dtype()) }, 2);
}

MusicFeaturizer DiffusionModelImpl::featurizer()
{
    return [this] (const torch::Tensor& mel) { return encoderFeatures (mel, false); };
}

BeatGrid DiffusionModelImpl::findBeats (const float* mel, int frames, BeatGrid given)
{
    const bool needBars = config.barPhase && ! given.hasBars();
    if (! given.seconds.empty() && (! needBars || ! beat_net))
        return given;
    if (! beat_net)
        return BeatGrid { conditionBeats (mel, frames), {}, {} };
    const auto a = beat_net->activations (mel, frames);
    BeatDecoderOptions decoding;
    decoding.preferredBpm = beat_net->config.decoderPreferredBpm; // where this network's activations put the level
    auto beats = given.seconds.empty() ? decodeBeats (a.beat, decoding) : given.seconds;
    return needBars ? decodeBars (std::move (beats), a.downbeat) : BeatGrid { std::move (beats), {}, {} };
}

torch::Tensor DiffusionModelImpl::beatRows (const BeatGrid& grid, int frames) const
{
    auto phase = beatPhaseFeatures (grid.seconds, frames, layout::motionFps);
    auto rows = torch::from_blob (phase.data(), { frames, beatPhaseWidth }).clone();
    if (! config.barPhase)
        return rows;
    auto bars = barPhaseFeatures (grid, frames, layout::motionFps);
    return torch::cat ({ rows, torch::from_blob (bars.data(), { frames, barPhaseWidth }) }, 1);
}

torch::Tensor DiffusionModelImpl::pieceFeatures (const MelFrames& mel, int fromFrame, const BeatGrid& given,
                                                 BeatGrid* followed)
{
    if (followed != nullptr)
        *followed = {};
    if (! config.beatPhase)
        return {};
    const int total = (mel.frames + 2) / 3, first = std::clamp (fromFrame - trackingContext, 0, mel.frames / 3);
    check (std::is_sorted (given.seconds.begin(), given.seconds.end()),
           "beat phase: the given beats are not in ascending order");
    const double offset = first / double (layout::motionFps);
    const auto grid = findBeats (mel.values.data() + std::ptrdiff_t (first) * 3 * layout::melBins,
                                 mel.frames - 3 * first, shiftedBeats (given, -offset, -1.0));
    if (followed != nullptr)
        *followed = first == 0 ? grid : shiftedBeats (grid, offset, -std::numeric_limits<double>::infinity());
    auto out = torch::zeros ({ total, beatPhaseWidth + (config.barPhase ? barPhaseWidth : 0) });
    out.narrow (0, first, total - first).copy_ (beatRows (grid, total - first));
    return out;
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

std::vector<torch::Tensor> DiffusionModelImpl::trainableParameters()
{
    return denoiser->parameters();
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
