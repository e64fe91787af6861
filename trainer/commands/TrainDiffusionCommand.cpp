// `ictus train-diffusion`: the diffusion stage (spec §6) on a folder in ConductorMotion100 layout.
#include "commands/Commands.h"
#include "training/TrainingLoop.h"
#include "ictus/Error.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "diffusion/DiffusionTraining.h"
#include "diffusion/FeatureCache.h"
#include "beats/BeatPhase.h"
#include "core/Format.h"
#include "core/Sha256.h"
#include "models/MotionEncoder.h"
#include "support/Checks.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
struct DiffusionArgs
{
    TrainingArgs run;
    std::string musicEncoder, preset = "default";
    std::string init; ///< --init: a diffusion model whose denoiser the run starts from
    DenoiserConfig denoiser;
    TrainingStepOptions step;
    bool b1 = false, b4 = false, b10 = false, faithful = false, paperElbow = false, epsilon = false,
         noFeatureCache = false;
    bool rawMotion = false;            ///< diffuse the raw coordinates, as the reference does
    bool beatPhase = false;            ///< condition on the tracked beat phase too
    bool barPhase = false;             ///< and on the bar phase and meter (implies beatPhase)
    std::string beatsFrom = "tracker"; ///< --beat-phase-from: tracker, or truth where truth.json has beats
    std::pair<std::vector<float>, double> motionStats; ///< the train split's mean and scale (empty mean: raw)
};

void applyPreset (DiffusionArgs& a, CLI::App& command)
{
    if (a.preset == "paper")
    {
        // The reference recipe: batch 64 (2 GPUs x 32), lr 2e-4, 30 s windows, one random chunk per folder, every bug.
        if (command.count ("--batch") == 0)
            a.run.batch = 64;
        if (command.count ("--window") == 0)
            a.run.windowSeconds = 30;
        a.run.scheme = SamplingScheme::randomChunk;
        if (command.count ("--fixed") == 0)
            a.faithful = true;
        a.rawMotion = true;
    }
    if (a.faithful)
        a.b1 = a.b4 = a.b10 = true;
    a.step.switches.faithfulMask60 = a.b1;
    a.step.switches.faithfulFrameDropout = a.b4;
    a.step.switches.faithfulEncoderBatchNorm = a.b10;
    a.step.weights.elbowSign = a.paperElbow ? ElbowSign::paper : ElbowSign::code;
}

DiffusionModelConfig modelConfig (const DiffusionArgs& a)
{
    DiffusionModelConfig config;
    config.denoiser = a.denoiser;
    config.prediction = a.epsilon ? Prediction::epsilon : Prediction::x0;
    config.trainedFrames = windowFramesFor (a.run.windowSeconds);
    config.guidanceTrained = ! a.b4 && a.step.switches.conditionDropout > 0;
    config.beatPhase = a.beatPhase || a.barPhase;
    config.barPhase = a.barPhase;
    config.denoiser.musicFeats = config.conditionWidth();
    config.motionMean = a.motionStats.first;
    config.motionScale = a.motionStats.second;
    check (config.trainedFrames <= config.denoiser.numFrames,
           "--window " + std::to_string (a.run.windowSeconds) + " s is longer than the position table ("
               + std::to_string (config.denoiser.numFrames) + " frames)");
    return config;
}

/** Loads the music encoder into the model from a contrastive-stage checkpoint (with the motion encoder, returned for
   the feature loss) or from a diffusion model (no motion encoder: the feature loss must be off). */
MotionEncoder loadEncoders (DiffusionModel& model, const std::string& path, bool featureLoss)
{
    const auto checkpoint = loadCheckpoint (path);
    const bool diffusion = checkpoint.kind == diffusionKind;
    if (diffusion && featureLoss)
        throw Error (path, "is a diffusion model: it has no motion encoder for the feature loss",
                     "--w-feat 0, or a contrastive-stage checkpoint", "a feature loss weight above 0");
    if (checkpoint.kind != "m2snet" && ! diffusion)
        throw Error (path, "not a contrastive-stage checkpoint",
                     "kind m2snet (from train-contrastive or import), or a diffusion model with --w-feat 0",
                     "kind " + checkpoint.kind);
    loadModule (*model->music_encoder, checkpoint, "music_encoder.");
    if (diffusion)
        return MotionEncoder (nullptr);
    MotionEncoder motionEncoder;
    loadModule (*motionEncoder, checkpoint, "motion_encoder.");
    motionEncoder->eval();
    for (auto& p : motionEncoder->parameters())
        p.set_requires_grad (false);
    return motionEncoder;
}

/** --init: the run takes the model's sizes, condition and motion normalization (so its weights mean what they meant);
    only the context frames may differ. Refuses a model whose condition differs from the one asked for. */
void adoptInitConfig (DiffusionArgs& a, const Checkpoint& init)
{
    const auto c = DiffusionModelConfig::fromJson (init.config);
    const bool beat = a.beatPhase || a.barPhase;
    if (c.beatPhase != beat || c.barPhase != a.barPhase)
        throw Error (
            init.path, "--init: the model's condition differs from this run's",
            std::string ("beat phase ") + (c.beatPhase ? "on" : "off") + ", bar phase " + (c.barPhase ? "on" : "off"),
            std::string ("beat phase ") + (beat ? "on" : "off") + ", bar phase " + (a.barPhase ? "on" : "off"));
    if (c.prediction != (a.epsilon ? Prediction::epsilon : Prediction::x0))
        throw Error (init.path, "--init: the model predicts the other target", a.epsilon ? "epsilon" : "x0",
                     a.epsilon ? "x0" : "epsilon");
    const int context = a.denoiser.contextFrames;
    a.denoiser = c.denoiser;
    a.denoiser.contextFrames = context;
    a.motionStats = { c.motionMean, c.motionScale };
}

/** Copies every denoiser tensor of the --init model into `denoiser`, which may have more (a context embedding the model
    lacks starts at zero, so the run starts as the model was) but not fewer. */
void initDenoiser (Denoiser& denoiser, const Checkpoint& init)
{
    Denoiser from (DiffusionModelConfig::fromJson (init.config).denoiser);
    loadModule (*from, init, "denoiser.");
    auto target = denoiser->named_parameters();
    torch::NoGradGuard noGrad;
    for (const auto& p : from->named_parameters())
    {
        const auto* t = target.find (p.key());
        if (t == nullptr || t->sizes() != p.value().sizes())
            throw Error (init.path, "--init: denoiser tensor " + p.key() + " does not fit this run's denoiser");
        t->copy_ (p.value());
    }
}

class DiffusionTask : public TrainingTask
{
public:
    DiffusionTask (DiffusionArgs& argsIn, const Checkpoint* init) : args (argsIn), model (modelConfig (argsIn))
    {
        if (init != nullptr)
            initDenoiser (model->denoiser, *init);
        if (! args.musicEncoder.empty())
        {
            motionEncoder = loadEncoders (model, args.musicEncoder, args.step.weights.feature != 0.0);
            if (args.step.weights.feature == 0.0)
                return; // the feature term would be computed (an ST-GCN pass per step) and multiplied by 0
            args.step.motionFeatures = [this] (const torch::Tensor& x) {
                return motionEncoder->features (x.view ({ x.size (0), x.size (1), 13, 2 })).back();
            };
        }
    }

    void attachData (const ConductorDataset& train, const ConductorDataset* val) override
    {
        if (args.b10 || args.noFeatureCache)
            return; // B10 runs the encoder with train-mode BatchNorm, so its features depend on the batch
        trainFeatures = cache (train);
        if (val != nullptr)
            valFeatures = cache (*val);
    }

    bool needsMel (bool validation) const override { return (validation ? valFeatures : trainFeatures).empty(); }

    std::vector<torch::Tensor> trainableParameters() override { return model->trainableParameters(); }
    torch::nn::Module& module() override { return *model; }

    std::map<std::string, double> step (const Batch& batch, torch::Generator& gen, bool training) override
    {
        model->train (training);
        const auto x0 = batch.motion.view ({ batch.motion.size (0), batch.motion.size (1), 26 });
        const auto& features = training ? trainFeatures : valFeatures;
        auto options = args.step;
        options.sampleKeys =
            batch.keys; // each window's noise, time step and masks its own: the same in any batch or process
        auto terms =
            features.empty()
                ? trainingStep (model, batch.mel, x0, options, gen)
                : trainingStepFromFeatures (model, features.batch (batch.windows, int (x0.size (1))), x0, options, gen);
        if (training)
            terms.total.backward();
        std::map<std::string, double> logged { { "loss", terms.total.item<double>() },
                                               { "rec", terms.reconstruction.item<double>() },
                                               { "vel", terms.velocity.item<double>() },
                                               { "elbow", terms.elbow.item<double>() },
                                               { "head", terms.head.item<double>() } };
        if (args.step.weights.feature != 0.0) // a term at weight 0 is not computed: a logged 0 would read as perfect
            logged["feat"] = terms.feature.item<double>();
        if (args.step.weights.bone != 0.0)
            logged["bone"] = terms.bone.item<double>();
        return logged;
    }

    Checkpoint checkpoint (const nlohmann::json& metadata) override
    {
        return makeDiffusionCheckpoint (model, metadata);
    }
    void load (const Checkpoint& c) override { loadModule (*model, c); }
    std::string kind() const override { return diffusionKind; }

private:
    MusicFeatureCache cache (const ConductorDataset& data)
    {
        const auto start = std::chrono::steady_clock::now();
        MusicFeatureCache c (model, data,
                             args.beatsFrom == "truth" ? BeatSource::truthWhereKnown : BeatSource::tracked);
        std::printf ("music features of %s cached: %d clips, %.1f MB in %.1f s\n", data.folder().c_str(), data.size(),
                     double (c.bytes()) / 1e6,
                     std::chrono::duration<double> (std::chrono::steady_clock::now() - start).count());
        return c;
    }

    DiffusionArgs& args;
    DiffusionModel model;
    MotionEncoder motionEncoder { nullptr };
    MusicFeatureCache trainFeatures, valFeatures;
};

void runTrainDiffusion (DiffusionArgs& args, CLI::App& command)
{
    applyPreset (args, command);
    if (args.beatsFrom == "truth" && (! (args.beatPhase || args.barPhase) || args.b10 || args.noFeatureCache))
        throw Error ("--beat-phase-from truth needs --beat-phase and the feature cache (not --faithful-b10 or "
                     "--no-feature-cache)");
    if (args.step.weights.boneBelow < 1.0 && args.step.weights.bone == 0.0)
        throw Error ("--w-bone-below " + formatNumber (args.step.weights.boneBelow)
                     + " limits a bone term that is off: give --w-bone too");
    if (args.musicEncoder.empty())
        throw Error (
            "--music-encoder is required: the contrastive stage's checkpoint (from train-contrastive or import)");
    std::optional<Checkpoint> init;
    if (! args.init.empty())
    {
        init = loadCheckpoint (args.init, diffusionKind);
        adoptInitConfig (args, *init);
    }
    else if (! args.rawMotion)
    {
        args.motionStats = motionStatistics (ConductorDataset (args.run.data, "train", BadFolderPolicy::skip));
        std::printf ("motion normalization: mean pose of the train split, scale %.5f\n", args.motionStats.second);
    }
    else
        args.motionStats = { {}, 1.0 };
    torch::manual_seed (args.run.seed); // the initial weights, too, follow --seed
    if (args.denoiser.contextFrames > 0 && args.b1)
        throw Error ("--context-frames cannot train under --faithful-b1 (the 60-frame mask)");
    DiffusionTask task (args, init ? &*init : nullptr);
    args.run.recipe = { { "stage", "diffusion" },
                        { "preset", args.preset },
                        { "music_encoder", fs::path (args.musicEncoder).filename().string() },
                        { "music_encoder_sha256", fileSha256 (args.musicEncoder) }, // a resume refuses another
                        { "b1", args.b1 },
                        { "b4", args.b4 },
                        { "b10", args.b10 },
                        { "normalized_motion", ! args.rawMotion },
                        { "beat_phase", args.beatPhase || args.barPhase },
                        { "bar_phase", args.barPhase },
                        { "beat_phase_from", args.beatsFrom },
                        { "condition_dropout", args.step.switches.conditionDropout },
                        { "init", args.init.empty() ? "" : fs::path (args.init).filename().string() },
                        { "context_dropout", args.step.contextDropout },
                        { "weights",
                          { { "rec", args.step.weights.reconstruction },
                            { "feat", args.step.weights.feature },
                            { "vel", args.step.weights.velocity },
                            { "elbow", args.step.weights.elbow },
                            { "head", args.step.weights.head },
                            { "bone", args.step.weights.bone },
                            { "bone_below", args.step.weights.boneBelow },
                            { "paper_elbow_sign", args.paperElbow } } } };
    runTraining (task, args.run);
}
} // namespace

void addTrainDiffusionCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("train-diffusion",
                                        "Train the diffusion stage (denoiser conditioned on the frozen music encoder)");
    auto args = std::make_shared<DiffusionArgs>();
    addTrainingOptions (*command, args->run);
    command
        ->add_option ("--music-encoder", args->musicEncoder,
                      "The contrastive stage's checkpoint (music encoder + ST-GCN for the feature loss), or a "
                      "diffusion model whose music encoder to reuse (with --w-feat 0)")
        ->check (CLI::ExistingFile);
    command
        ->add_option ("--preset", args->preset, "default (our fixed recipe) or paper (the reference's recipe and bugs)")
        ->check (CLI::IsMember ({ "default", "paper" }))
        ->capture_default_str();
    command->add_option ("--layers", args->denoiser.layers, "Denoiser layers")->capture_default_str();
    command->add_option ("--latent", args->denoiser.latent, "Denoiser width")->capture_default_str();
    command->add_option ("--ffn", args->denoiser.ffn, "FFN width")->capture_default_str();
    command->add_option ("--heads", args->denoiser.heads, "Attention heads")->capture_default_str();
    command->add_option ("--positions", args->denoiser.numFrames, "Rows of the position table (longest window)")
        ->capture_default_str();
    command
        ->add_option ("--local-kernel", args->denoiser.localKernel,
                      "Frames of a temporal convolution after each layer (odd; 0 = none, as the reference)")
        ->capture_default_str();
    command->add_flag ("--split-stylization", args->denoiser.splitStylization,
                       "Each stylization's scale and shift from the timestep and the music apart, the music's part "
                       "computed once per window (not in the reference, whose per-frame product runs every step)");
    command
        ->add_option ("--context-frames", args->denoiser.contextFrames,
                      "Train with up to this many leading frames of each window given clean (not in the reference): "
                      "long pieces then continue each window from the last (0 = none)")
        ->check (nonNegative())
        ->capture_default_str();
    command
        ->add_option ("--context-dropout", args->step.contextDropout,
                      "With --context-frames: the share of windows trained with none given (a piece's first)")
        ->check (between (0.0, 1.0))
        ->capture_default_str();
    command
        ->add_option ("--init", args->init,
                      "Start the denoiser from this diffusion model's weights, sizes, condition and motion "
                      "normalization (new context weights start at zero)")
        ->check (CLI::ExistingFile);
    command
        ->add_option ("--guidance-dropout", args->step.switches.conditionDropout,
                      "Rate of condition dropout (whole samples; per frame under B4)")
        ->capture_default_str();
    command->add_option ("--w-rec", args->step.weights.reconstruction, "Weight of the x0 MSE")->capture_default_str();
    command->add_option ("--w-feat", args->step.weights.feature, "Weight of the ST-GCN feature L1")
        ->capture_default_str();
    command->add_option ("--w-vel", args->step.weights.velocity, "Weight of the velocity loss")->capture_default_str();
    command->add_option ("--w-elbow", args->step.weights.elbow, "Weight of the elbow/wrist term")
        ->capture_default_str();
    command->add_option ("--w-head", args->step.weights.head, "Weight of the head-velocity term")
        ->capture_default_str();
    command
        ->add_option ("--w-bone", args->step.weights.bone,
                      "Weight of the bone-length term: each drawn limb's length in the predicted x0 against the "
                      "target's, frame by frame (not in the reference; 0 = off)")
        ->capture_default_str();
    command
        ->add_option ("--w-bone-below", args->step.weights.boneBelow,
                      "The bone-length term only at noise levels t / T below this, where the predicted x0 is sharp "
                      "(1 = at every step)")
        ->check (CLI::Range (0.0, 1.0))
        ->check ([] (const std::string& v) { return std::stod (v) > 0.0 ? "" : "must be above 0 (0 leaves no term)"; })
        ->capture_default_str();
    command->add_flag ("--paper-elbow-sign", args->paperElbow,
                       "The elbow term as a penalty (the paper's sign) instead of the code's reward");
    command->add_flag ("--raw-motion", args->rawMotion,
                       "Diffuse the raw coordinates (the reference; --preset paper) instead of the train split's "
                       "motion normalized to unit scale");
    command->add_flag ("--no-feature-cache", args->noFeatureCache,
                       "Run the music encoder on every window instead of caching each clip's features once (memory: "
                       "0.46 MB per minute of data)");
    command->add_flag ("--beat-phase", args->beatPhase,
                       "Condition on the music's tracked beat phase as well as the music encoder's features (not in "
                       "the paper: its encoder sees +-0.2 s, too little to know where the beat is)");
    command->add_flag ("--bar-phase", args->barPhase,
                       "Condition on the bar phase and meter too (implies --beat-phase): which way each beat goes; the "
                       "bars come from truth.json (--beat-phase-from truth) or a beat network (attach-beats)");
    command
        ->add_option ("--beat-phase-from", args->beatsFrom,
                      "With --beat-phase: the beats training takes the phase from, tracker (as generation) or truth (a "
                      "synthetic clip's truth.json beats, tracked elsewhere)")
        ->check (CLI::IsMember ({ "tracker", "truth" }))
        ->capture_default_str();
    command->add_flag ("--epsilon", args->epsilon, "Predict the noise instead of x0 (the paper's ablation)");
    command->add_flag ("--faithful", args->faithful, "All faithful switches (B1, B4, B10) on");
    command->add_flag ("--fixed", "With --preset paper: keep the paper's recipe but the fixed behaviour");
    command->add_flag ("--faithful-b1", args->b1, "B1: the 60-frame mask");
    command->add_flag ("--faithful-b4", args->b4, "B4: per-frame condition masking (no guidance)");
    command->add_flag ("--faithful-b10", args->b10, "B10: BatchNorm drift in the frozen music encoder");
    command->callback ([args, command] { runTrainDiffusion (*args, *command); });
}

} // namespace ictus::cli
