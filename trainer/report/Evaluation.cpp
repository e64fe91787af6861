#include "report/Evaluation.h"
#include "report/OtherClips.h"
#include "ictus/Conductor.h"
#include "ictus/Error.h"
#include "core/Sha256.h"
#include "core/Threads.h"
#include "data/Dataset.h"
#include "data/Skeleton.h"
#include "metrics/BeatConsistency.h"
#include "beats/Beats.h"
#include "metrics/MotionBeats.h"
#include "metrics/Metrics.h"
#include "models/Checkpoint.h"
#include "models/M2SGan.h"
#include "models/MotionEncoder.h"
#include "support/Progress.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <tuple>
#include <utility>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
torch::Tensor toTensor (const Motion& m)
{
    return torch::from_blob (const_cast<float*> (m.xy.data()), { m.frames, 13, 2 }).clone();
}

Motion fromTensor (const torch::Tensor& t)
{
    auto c = t.to (torch::kFloat32).contiguous().view ({ -1, 26 });
    Motion m;
    m.frames = int (c.size (0));
    m.xy.assign (c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    return m;
}

Motion fitLength (Motion m, int frames)
{
    const std::size_t width = 26;
    if (m.frames >= frames)
        m.xy.resize (std::size_t (frames) * width);
    else
        for (int f = m.frames; f < frames; ++f)
            m.xy.insert (m.xy.end(), m.xy.end() - long (width), m.xy.end());
    m.frames = frames;
    return m;
}

SystemResult meanPose (const std::vector<Motion>& truth)
{
    std::vector<double> sum (26, 0.0);
    int64_t frames = 0;
    for (const auto& m : truth)
        for (int f = 0; f < m.frames; ++f, ++frames)
            for (int i = 0; i < 26; ++i)
                sum[std::size_t (i)] += m.xy[std::size_t (f) * 26 + std::size_t (i)];
    SystemResult r;
    r.name = "mean pose";
    for (const auto& m : truth)
    {
        Motion p { m.frames, {} };
        for (int f = 0; f < m.frames; ++f)
            for (int i = 0; i < 26; ++i)
                p.xy.push_back (float (sum[std::size_t (i)] / double (frames)));
        r.motions.push_back (std::move (p));
    }
    return r;
}

/** n motions drawn without replacement from the other splits, or none when they hold fewer: motions of other
    pieces that are not the evaluated ones, as a model's are not. */
std::vector<Motion> otherSplitMotions (const OtherClips& others, int n, uint64_t seed)
{
    if (others.size() < n)
        return {};
    std::mt19937_64 rng (seed);
    std::vector<Motion> motions;
    for (int i : others.draw (n, rng))
        motions.push_back (others.motion (i));
    return motions;
}

/** Each clip gets another piece's motion: from the other splits when they hold enough clips (independent of the
    evaluated clips, so the FGD is that of two independent samples), else another clip of this split drawn with
    replacement (its FGD then shares the evaluated clips and reads lower). */
SystemResult randomOtherClip (const std::vector<Motion>& truth, const std::vector<Motion>& others, uint64_t seed)
{
    SystemResult r;
    r.name = others.empty() ? "random other clip (same split)" : "random other clip";
    std::mt19937_64 rng (seed);
    const int n = int (truth.size());
    for (int i = 0; i < n; ++i)
    {
        const auto other = [&] { return std::size_t (n < 2 ? i : (i + 1 + int (rng() % uint64_t (n - 1))) % n); };
        const auto& motion = others.empty() ? truth[other()] : others[std::size_t (i)];
        r.motions.push_back (fitLength (motion, truth[std::size_t (i)].frames));
    }
    return r;
}

/** What a diffusion model is asked for in this evaluation; ictus::Error when it cannot conduct so. */
Request requestFor (const EvaluationSettings& s, const Conductor& conductor)
{
    Request request;
    if (s.steps > 0)
        request.steps = s.steps;
    if (s.guidance >= 0.0f)
        request.guidance = s.guidance;
    else if (s.protocol == "paper" && conductor.info().supportsGuidance)
        request.guidance = 1.0f; // as generate, unless faithful
    request.bfloat16 = s.bfloat16;
    request.overlapFrames = s.overlap;
    request.smooth = request.holdLimbs = false; // scored raw here; presentedCopy makes the "as shown" rows
    std::tie (request.guidanceLow, request.guidanceHigh) = s.guidanceInterval;
    request.alwaysGuided = s.alwaysGuided;
    try
    {
        conductor.validate (request); // a guidance, an interval or steps it cannot conduct at
    }
    catch (const Error& e)
    {
        throw Error (conductor.modelId() + ": " + e.what());
    }
    return request;
}

/** Refuses, before any generation, a system that could not be conducted as asked. */
void checkSystems (const EvaluationSettings& s)
{
    std::vector<std::string> paths = s.baselines;
    if (! s.model.empty())
        paths.insert (paths.begin(), s.model);
    for (const auto& path : paths)
        if (loadCheckpoint (path).kind != "m2sgan")
            requestFor (s, *Conductor::load (path));
}

SystemResult generated (const std::string& path, const Evaluation& e, const std::vector<Motion>& truth)
{
    const auto& s = e.settings;
    const auto checkpoint = loadCheckpoint (path);
    SystemResult r;
    r.name = fs::path (path).stem().string() + " (" + checkpoint.kind + ")";
    r.file = path;
    r.sha256 = fileSha256 (path);
    Progress progress ("generate " + fs::path (path).filename().string(), double (e.mels.size()), { "clips" });
    if (checkpoint.kind == "m2sgan")
    {
        M2SGanGenerator generator;
        loadModule (*generator, checkpoint);
        PieceGeneration options;
        options.faithful = s.protocol == "paper";
        for (std::size_t i = 0; i < e.mels.size(); ++i, progress.update (double (i)))
        {
            options.seed = s.seed + i;
            const auto mel = torch::from_blob (const_cast<float*> (e.mels[i].values.data()), { e.mels[i].frames, 128 });
            r.motions.push_back (fitLength (fromTensor (generatePiece (generator, mel, options)), truth[i].frames));
        }
    }
    else
    {
        auto conductor = Conductor::load (path);
        auto request = requestFor (s, *conductor);
        r.metrics["guidance"] = conductor->guidanceFor (request); // a distilled model's: the one in its weights
        r.metrics["steps"] = conductor->stepsFor (request);
        const bool followsBeats = conductor->info().followsBeats;
        for (std::size_t i = 0; i < e.mels.size(); ++i, progress.update (double (i)))
        {
            request.seed = s.seed + i;
            request.beats = s.conditionOnTruth && followsBeats ? e.truthBeats[i] : BeatGrid {};
            r.motions.push_back (fitLength (conductor->generate (e.mels[i], request).raw, truth[i].frames));
        }
    }
    progress.finish();
    return r;
}

SystemResult presentedCopy (const SystemResult& system, const Presentation& how)
{
    SystemResult r;
    r.name = system.name + (how.holdLimbs ? " smoothed, limbs held" : " smoothed");
    for (const char* setting : { "guidance", "steps" })
        if (system.metrics.contains (setting))
            r.metrics[setting] = system.metrics[setting];
    for (const auto& m : system.motions)
        r.motions.push_back (presentMotion (m, how));
    return r;
}

MotionEncoder featureExtractor (const std::string& path)
{
    const auto checkpoint = loadCheckpoint (path);
    if (checkpoint.kind != "m2snet")
        throw Error (path, "not a feature extractor", "kind m2snet (an ST-GCN from train-contrastive or import)",
                     "kind " + checkpoint.kind);
    MotionEncoder encoder;
    loadModule (*encoder, checkpoint, "motion_encoder.");
    encoder->eval();
    return encoder;
}

ClipTensors featuresOf (MotionEncoder& encoder, const std::vector<Motion>& motions)
{
    c10::InferenceMode guard;
    ClipTensors features;
    for (const auto& m : motions)
        features.push_back (encoder->features (toTensor (m).unsqueeze (0)).back()[0].clone());
    return features;
}

void scoreSystem (SystemResult& r, const Evaluation& e, const ClipTensors& truthMotion,
                  const ClipTensors& truthFeatures, const ClipTensors& features)
{
    const bool paper = e.settings.protocol == "paper";
    ClipTensors motion;
    for (const auto& m : r.motions)
        motion.push_back (toTensor (m));
    auto& out = r.metrics;
    out["mse"] = motionMse (motion, truthMotion);
    out["jitter"] = motionJitter (motion);
    out["se_l1"] = featureL1 (features, truthFeatures);
    out["latent_mse"] = featureMse (features, truthFeatures);
    const double fgd = (paper ? fgdPaper (truthFeatures, features) : fgdCorrected (truthFeatures, features)).distance;
    out["fgd"] = std::max (fgd, 0.0); // a distance: the ground truth's own is a rounding error below 0, shown as 0
    if (features.size() >= 2)
        out["diversity"] =
            paper ? diversityPaper (features, e.settings.seed) : diversityCorrected (features, e.settings.seed);
    std::vector<BeatScore> forward, backward;
    for (std::size_t i = 0; i < r.motions.size(); ++i)
    {
        const auto beats = motionBeats (r.motions[i]);
        if (paper)
            forward.push_back (beatConsistencyPaper (musicBeats (e.mels[i]).frames, beats.frames));
        else
        {
            const auto both = beatConsistencyCorrected (e.musicBeatSeconds[i], beats.seconds);
            forward.push_back (both.musicToMotion);
            backward.push_back (both.motionToMusic);
        }
    }
    skeleton::Plausibility all;
    for (const auto& m : r.motions)
    {
        const auto p = skeleton::plausibility (m);
        all.frames += p.frames, all.framesOutside += p.framesOutside, all.framesStretched += p.framesStretched;
        all.maxStretch = std::max (all.maxStretch, p.maxStretch);
    }
    out["frames"] = all.frames;
    out["frames_outside"] = all.framesOutside;
    out["frames_stretched_10pc"] = all.framesStretched;
    out["max_bone_stretch"] = all.maxStretch;
    out["bc"] = meanBeatScore (forward).mean;
    if (! paper)
        out["bc_motion_to_music"] = meanBeatScore (backward).mean;
}

/** Says when --fgd-floor gave no floor, or one whose 5-95 % rest on too few draws to mean much. */
void warnAboutFloor (int draws, const nlohmann::json& floor, int pool, int clips)
{
    constexpr int fewDraws = 20;
    if (draws > 0 && floor.is_null())
        std::fprintf (stderr,
                      "warning: --fgd-floor: no floor: the other splits hold %d clips, fewer than the %d evaluated\n",
                      pool, clips);
    else if (draws > 0 && draws < fewDraws)
        std::fprintf (stderr,
                      "warning: --fgd-floor %d: its 5-95 %% come from under %d draws (the model card uses 200)\n",
                      draws, fewDraws);
}
} // namespace

Evaluation evaluate (const EvaluationSettings& settings)
{
    check (settings.protocol == "paper" || settings.protocol == "corrected", "--protocol must be paper or corrected");
    check (settings.fgdFloorDraws == 0 || settings.protocol == "corrected",
           "--fgd-floor: only the corrected protocol's FGD has a floor here");
    if (settings.features.empty())
        throw Error ("--features CKPT is required: the ST-GCN feature extractor for FGD, Diversity and SE (a "
                     "train-contrastive checkpoint)");
    setThreadCount (settings.threads);
    Evaluation e;
    e.settings = settings;
    const ConductorDataset data (settings.data, settings.split, BadFolderPolicy::skip);
    e.skippedClips = data.problems();
    if (! e.skippedClips.empty() && ! settings.skipBadClips)
        throw Error ("evaluate: " + std::to_string (e.skippedClips.size()) + " folder"
                     + (e.skippedClips.size() == 1 ? "" : "s") + " of " + data.folder()
                     + " cannot be evaluated, so its figures would not be the split's; the first: "
                     + e.skippedClips.front() + " (--skip-bad-clips evaluates the other " + std::to_string (data.size())
                     + ", naming these in the results)");
    const int n = settings.clips > 0 ? std::min (settings.clips, data.size()) : data.size();
    check (n >= 2, "evaluate: FGD and Diversity need at least 2 clips; " + data.folder() + " gives "
                       + std::to_string (n)
                       + " (a small synth-data run writes 1 test clip: more --hours, or --split train)");
    for (const auto& problem : e.skippedClips)
        std::fprintf (stderr, "warning: not evaluated: %s\n", problem.c_str());
    auto encoder = featureExtractor (settings.features); // its kind checked before the generation's minutes
    checkSystems (settings);
    std::vector<Motion> truth;
    for (int i = 0; i < n; ++i)
    {
        e.clipNames.push_back (data.clip (i).name);
        e.mels.push_back (data.readMel (i));
        truth.push_back (data.readMotion (i));
        e.truthBeats.push_back (readTruthGrid (data.clip (i).folder));
        const auto& beats = settings.trueBeats ? e.truthBeats.back().seconds : std::vector<double> {};
        e.musicBeatSeconds.push_back (beats.empty() ? musicBeats (e.mels.back()).seconds : beats);
    }
    e.systems.push_back ({ "ground truth", truth, nlohmann::json::object(), {}, {} });
    e.systems.push_back (meanPose (truth));
    const OtherClips others (settings.data, settings.split);
    e.systems.push_back (randomOtherClip (truth, otherSplitMotions (others, n, settings.seed), settings.seed));
    const auto firstGenerated = e.systems.size();
    if (! settings.model.empty())
        e.systems.push_back (generated (settings.model, e, truth));
    for (const auto& baseline : settings.baselines)
        e.systems.push_back (generated (baseline, e, truth));
    for (std::size_t i = firstGenerated, generatedCount = e.systems.size(); settings.presented && i < generatedCount;
         ++i)
        e.systems.push_back (presentedCopy (e.systems[i], settings.presentation));
    const auto truthFeatures = featuresOf (encoder, truth);
    ClipTensors truthMotion;
    for (const auto& m : truth)
        truthMotion.push_back (toTensor (m));
    for (auto& system : e.systems)
        scoreSystem (system, e, truthMotion, truthFeatures, featuresOf (encoder, system.motions));
    const auto clipMean = [&] (const Motion& m) { return featuresOf (encoder, { m }).front().mean (1, true); };
    e.fgdFloor = fgdFloor (others, truthFeatures, clipMean, settings.fgdFloorDraws, settings.seed);
    warnAboutFloor (settings.fgdFloorDraws, e.fgdFloor, others.size(), int (truth.size()));
    return e;
}

std::string metricTable (const Evaluation& e)
{
    const bool paper = e.settings.protocol == "paper";
    std::ostringstream out;
    char line[256];
    std::snprintf (line, sizeof line, "%-34s %10s %12s %8s %8s %12s %10s %8s %8s %8s\n", "system", "MSE", "FGD", "BC",
                   paper ? "" : "BC m->M", "Diversity", "SE", "jitter", "outside", ">10%");
    out << line;
    for (const auto& s : e.systems)
    {
        const auto& m = s.metrics;
        std::snprintf (line, sizeof line, "%-34s %10.5f %12.3f %8.4f %8s %12.3f %10.4f %8.5f %8d %7.1f%%\n",
                       s.name.c_str(), m.value ("mse", NAN), m.value ("fgd", NAN), m.value ("bc", NAN),
                       paper ? "" : std::to_string (m.value ("bc_motion_to_music", NAN)).substr (0, 6).c_str(),
                       m.value ("diversity", NAN), m.value ("se_l1", NAN), m.value ("jitter", NAN),
                       m.value ("frames_outside", 0),
                       100.0 * m.value ("frames_stretched_10pc", 0.0) / std::max (1.0, m.value ("frames", 1.0)));
        out << line;
    }
    out << "(BC: the music's beats the motion's meet" << (paper ? "" : "; m->M: the motion's the music's")
        << "; SE: L1 of the ST-GCN features against the truth's; jitter: mean |second difference| of the coordinates;"
           " outside: frames with a keypoint outside the image; >10%: frames with a limb 10 % off its mean length)\n";
    if (! e.fgdFloor.is_null())
        out << "FGD of other ground-truth clips (" << e.fgdFloor["draws"] << " draws of " << e.fgdFloor["clips"]
            << " from " << e.fgdFloor["pool"] << "): mean " << e.fgdFloor["mean"].get<double>() << ", 5-95 % "
            << e.fgdFloor["p05"].get<double>() << " - " << e.fgdFloor["p95"].get<double>() << ", min "
            << e.fgdFloor["min"].get<double>() << "\n";
    return out.str();
}

nlohmann::json evaluationJson (const Evaluation& e)
{
    const auto& s = e.settings;
    nlohmann::json out = {
        { "data", s.data },
        { "split", s.split },
        { "protocol", s.protocol },
        { "clips", e.clipNames.size() },
        { "features", s.features },
        { "steps", s.steps > 0 ? nlohmann::json (s.steps) : nlohmann::json ("each model's default") },
        { "guidance", s.guidance >= 0.0f ? nlohmann::json (s.guidance) : nlohmann::json ("each model's default") },
        { "guidance_interval", { s.guidanceInterval.first, s.guidanceInterval.second } },
        { "always_guided", s.alwaysGuided },
        { "bfloat16", s.bfloat16 && nativeBfloat16() },
        { "seed", s.seed },
        { "overlap", s.overlap },
        { "presented", s.presented },
        { "limbs_held", s.presentation.holdLimbs }
    };
    if (! e.skippedClips.empty())
        out["skipped_clips"] = e.skippedClips;
    for (const auto& system : e.systems)
    {
        nlohmann::json row { { "name", system.name }, { "metrics", system.metrics } };
        if (! system.file.empty())
            row["model"] = { { "file", system.file }, { "sha256", system.sha256 } };
        out["systems"].push_back (row);
    }
    if (! e.fgdFloor.is_null())
        out["fgd_floor"] = e.fgdFloor;
    return out;
}

} // namespace ictus::cli
