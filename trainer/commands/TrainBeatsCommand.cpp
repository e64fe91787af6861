// `ictus train-beats`: the beat network on data with true beats (truth.json, from synth-data); `ictus attach-beats`:
// a copy of a diffusion model that finds its condition's beats with that network.
#include "commands/Commands.h"
#include "training/TrainingLoop.h"
#include "ictus/Error.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "models/BeatNet.h"

#include <cstdio>
#include <optional>

namespace ictus::cli
{

namespace
{
/** The checkpoint kind of beat networks. */
const char* const beatNetKind = "beatnet";

struct BeatArgs
{
    TrainingArgs run;
    BeatNetConfig net;
};

/** Every clip's beat and downbeat targets at the motion rate; throws when a clip has no true beats. */
std::vector<torch::Tensor> targetsOf (const ConductorDataset& data)
{
    std::vector<torch::Tensor> targets;
    for (int i = 0; i < data.size(); ++i)
    {
        const auto grid = readTruthGrid (data.clip (i).folder);
        if (grid.seconds.size() < 2)
            throw Error (data.clip (i).folder, "has no true beats",
                         "a truth.json with beats (ictus synth-data writes one)", "none");
        std::vector<double> downbeats;
        for (std::size_t b = 0; b < grid.seconds.size(); ++b)
            if (grid.indexInBar[b] == 0)
                downbeats.push_back (grid.seconds[b]);
        targets.push_back (beatTargets (grid.seconds, downbeats, data.clip (i).motionFrames));
    }
    return targets;
}

class BeatTask : public TrainingTask
{
public:
    explicit BeatTask (const BeatNetConfig& c) : net (c) {}

    std::vector<torch::Tensor> trainableParameters() override { return net->parameters(); }
    torch::nn::Module& module() override { return *net; }
    std::string kind() const override { return beatNetKind; }
    Checkpoint checkpoint (const nlohmann::json& metadata) override
    {
        return makeCheckpoint (beatNetKind, *net, net->config.toJson(), metadata);
    }
    void load (const Checkpoint& c) override { loadModule (*net, c); }

    void attachData (const ConductorDataset& train, const ConductorDataset* val) override
    {
        trainTargets = targetsOf (train);
        if (val)
            valTargets = targetsOf (*val);
    }

    std::map<std::string, double> step (const Batch& batch, torch::Generator&, bool training) override
    {
        net->train (training);
        const auto& all = training ? trainTargets : valTargets;
        std::vector<torch::Tensor> rows;
        for (const auto& w : batch.windows)
            rows.push_back (all.at (std::size_t (w.clip)).narrow (0, w.start, batch.motion.size (1)));
        const auto targets = torch::stack (rows);
        torch::AutoGradMode grad (training);
        const auto logits = net->forward (batch.mel);
        const auto loss = beatLoss (logits, targets);
        if (training)
            loss.backward();
        const auto p = torch::sigmoid (logits.detach()).select (2, 0), t = targets.select (2, 0);
        return { { "loss", loss.item<double>() },
                 { "beat_on_beats", p.masked_select (t > 0.75).mean().template item<double>() },
                 { "beat_elsewhere", p.masked_select (t == 0).mean().template item<double>() } };
    }

private:
    BeatNet net;
    std::vector<torch::Tensor> trainTargets, valTargets;
};

void runTrainBeats (BeatArgs& args)
{
    BeatNetConfig::fromJson (args.net.toJson()); // validates
    args.run.recipe = { { "beat_net", args.net.toJson() },
                        { "targets", "truth.json beats and downbeats, +-1 frame at 0.5" } };
    torch::manual_seed (args.run.seed);
    BeatTask task (args.net);
    runTraining (task, args.run);
}

/** A trained beat network: from a train-beats checkpoint, or the one inside a diffusion model (attach-beats'
    output). */
struct BeatSource
{
    BeatNetConfig config;
    NamedTensors tensors;
    nlohmann::json metadata;
};

BeatSource beatSourceOf (const std::string& path)
{
    const auto checkpoint = loadCheckpoint (path);
    auto from =
        nlohmann::json { { "from", path.substr (path.find_last_of ('/') + 1) }, { "sha256", checkpoint.contentHash } };
    if (checkpoint.kind == beatNetKind)
    {
        from["training"] = checkpoint.metadata.value ("training", nlohmann::json());
        return { BeatNetConfig::fromJson (checkpoint.config), checkpoint.tensors, from };
    }
    const auto config =
        checkpoint.kind == diffusionKind ? DiffusionModelConfig::fromJson (checkpoint.config).beatNet : std::nullopt;
    if (! config)
        throw Error (path, "holds no beat network",
                     "kind beatnet (from train-beats) or a diffusion model with one (from attach-beats)",
                     "kind " + checkpoint.kind);
    BeatSource source { *config, {}, checkpoint.metadata.value ("beat_net", nlohmann::json::object()) };
    for (const auto& [name, value] : checkpoint.tensors)
        if (name.rfind ("beat_net.", 0) == 0)
            source.tensors.push_back ({ name.substr (9), value });
    source.metadata["via"] = from;
    return source;
}

void attachBeats (const std::string& modelPath, const std::string& beatsPath, const std::string& out,
                  std::optional<double> preferredBpm)
{
    auto model = loadCheckpoint (modelPath, diffusionKind);
    auto beats = beatSourceOf (beatsPath);
    if (preferredBpm)
        beats.config.decoderPreferredBpm = *preferredBpm;
    auto config = DiffusionModelConfig::fromJson (model.config);
    if (! config.beatPhase)
        throw Error (modelPath, "does not condition on the beat phase, so a beat network would change nothing",
                     "a model trained with --beat-phase or --bar-phase", "beat_phase off");
    config.beatNet = beats.config;
    NamedTensors tensors;
    for (auto& named : model.tensors)
        if (named.first.rfind ("beat_net.", 0) != 0)
            tensors.push_back (named);
    for (const auto& [name, value] : beats.tensors)
        tensors.push_back ({ "beat_net." + name, value });
    model.tensors = std::move (tensors);
    model.config = config.toJson();
    model.metadata["beat_net"] = beats.metadata;
    diffusionModelFrom (model); // refuses a mismatch before anything is written
    saveCheckpoint (out, model);
    std::printf ("wrote %s: %s finding its beats with %s's beat network (decoded around %g BPM; sha256 %s)\n",
                 out.c_str(), modelPath.c_str(), beatsPath.c_str(), beats.config.decoderPreferredBpm,
                 model.contentHash.c_str());
}
} // namespace

void addTrainBeatsCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("train-beats", "Train the beat network that finds a beat-phase model's beats "
                                                       "and bars (on data with truth.json)");
    auto args = std::make_shared<BeatArgs>();
    args->run.windowSeconds = 20;
    args->run.batch = 16;
    args->run.lr = 1e-3;
    args->run.clip = 1.0;
    addTrainingOptions (*command, args->run);
    command->add_option ("--channels", args->net.channels, "Width of the temporal layers")->capture_default_str();
    command->add_option ("--layers", args->net.layers, "Dilated layers (each doubles the context)")
        ->capture_default_str();
    command->add_option ("--kernel", args->net.kernel, "Temporal kernel (odd)")->capture_default_str();
    command->add_option ("--dropout", args->net.dropout, "Dropout while training")->capture_default_str();
    command->callback ([args] { runTrainBeats (*args); });
}

void addAttachBeatsCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("attach-beats", "Write a copy of a beat-phase diffusion model that finds its "
                                                        "beats with a trained beat network");
    auto model = std::make_shared<std::string>(), beats = std::make_shared<std::string>(),
         out = std::make_shared<std::string>();
    command->add_option ("--model", *model, "A diffusion checkpoint trained with --beat-phase")
        ->required()
        ->check (CLI::ExistingFile);
    command->add_option ("--beats", *beats, "A train-beats checkpoint, or a diffusion model whose beat network to take")
        ->required()
        ->check (CLI::ExistingFile);
    command->add_option ("--out", *out, "The copy to write")->required();
    auto preferred = std::make_shared<double> (0.0);
    command
        ->add_option ("--preferred-bpm", *preferred,
                      "The centre of the tempo prior its beats are decoded with, where a conductor beats (default: the "
                      "beat network's own, 100 unless set before)")
        ->check (CLI::Range (30.0, 300.0));
    command->callback (
        [=]
        {
            attachBeats (*model, *beats, *out,
                         command->count ("--preferred-bpm") > 0 ? std::optional<double> (*preferred) : std::nullopt);
        });
}

} // namespace ictus::cli
