// `ictus train-contrastive`: the M2S-Net stage (spec §3.4), the paper recipe by default.
#include "commands/Commands.h"
#include "training/TrainingLoop.h"
#include "ictus/Error.h"
#include "models/Contrastive.h"

#include <random>

namespace ictus::cli
{

namespace
{
struct ContrastiveArgs
{
    TrainingArgs run;
    ContrastiveRecipe recipe;
    std::string pairs = "schedule";
};

class ContrastiveTask : public TrainingTask
{
public:
    explicit ContrastiveTask (const ContrastiveArgs& a) : args (a) {}

    std::vector<torch::Tensor> trainableParameters() override { return net->parameters(); }
    torch::nn::Module& module() override { return *net; }
    std::string kind() const override { return "m2snet"; }
    Checkpoint checkpoint (const nlohmann::json& metadata) override
    {
        return makeCheckpoint ("m2snet", *net, {}, metadata);
    }
    void load (const Checkpoint& c) override { loadModule (*net, c); }

    std::map<std::string, double> step (const Batch& batch, torch::Generator&, bool training) override
    {
        // the pairs' offsets are drawn once per batch, keyed by the batch: every process of a job draws the same
        std::mt19937_64 rng (counterHash (args.run.seed, uint64_t (batch.epoch), uint64_t (batch.index)));
        if (! training)
            return evaluate (batch, rng);
        net->train();
        const auto mode = modeFor (batch.epoch);
        auto outcome =
            contrastiveObjective (net, buildPairs (batch.mel, batch.motion, mode, args.recipe.clipSeconds, rng));
        outcome.loss.backward();
        return { { "loss", outcome.loss.item<double>() },
                 { "acc", outcome.accuracy },
                 { "sync", outcome.syncMean },
                 { "non_sync", outcome.nonSyncMean } };
    }

private:
    PairMode modeFor (int64_t epoch) const
    {
        if (args.pairs == "easy")
            return PairMode::easy;
        if (args.pairs == "hard")
            return PairMode::hard;
        if (args.pairs == "super-hard")
            return PairMode::superHard;
        return pairModeForEpoch (int (epoch));
    }

    std::map<std::string, double> evaluate (const Batch& batch, std::mt19937_64& rng)
    {
        std::map<std::string, double> out;
        for (auto mode : { PairMode::easy, PairMode::hard, PairMode::superHard })
        {
            const auto outcome =
                contrastiveEvaluate (net, buildPairs (batch.mel, batch.motion, mode, args.recipe.clipSeconds, rng));
            out["acc_" + pairModeName (mode)] = outcome.accuracy;
            if (mode == PairMode::hard)
                out["loss"] = outcome.loss.item<double>();
        }
        return out;
    }

    const ContrastiveArgs& args;
    M2SNet net;
};

void runTrainContrastive (ContrastiveArgs& args, CLI::App& command)
{
    auto& run = args.run;
    if (command.count ("--steps") == 0 && command.count ("--epochs") == 0)
        run.epochs = args.recipe.epochs;
    args.recipe.epochs = run.epochs; // the recipe says what ran: 0 when --steps counts the run instead
    args.recipe.seed = run.seed;
    args.recipe.batchSize = run.batch;
    args.recipe.learningRate = run.lr;
    args.recipe.sampleSeconds = run.windowSeconds;
    args.recipe.validate();
    run.scheme = SamplingScheme::allChunks;
    run.shuffle = args.recipe.shuffle;
    run.recipe = args.recipe.toJson();
    run.recipe["pairs"] = args.pairs;
    torch::manual_seed (run.seed); // the initial weights, too, follow --seed
    ContrastiveTask task (args);
    runTraining (task, run);
}
} // namespace

void addTrainContrastiveCommand (CLI::App& app)
{
    auto* command = app.add_subcommand (
        "train-contrastive", "Train M2S-Net: the music encoder and ST-GCN motion encoder, contrastively (stage 1)");
    auto args = std::make_shared<ContrastiveArgs>();
    args->run.windowSeconds = args->recipe.sampleSeconds; // the paper recipe's values, so that --help shows them
    args->run.batch = args->recipe.batchSize;
    args->run.lr = args->recipe.learningRate;
    args->run.seed = args->recipe.seed;
    args->run.clip = 0.0; // the reference does not clip gradients in this stage
    addTrainingOptions (*command, args->run);
    command->add_option ("--clip-seconds", args->recipe.clipSeconds, "Length of each clip of a pair (<= window / 3)")
        ->capture_default_str();
    command->add_option ("--pairs", args->pairs, "schedule (easy in epoch 0, then hard), easy, hard or super-hard")
        ->check (CLI::IsMember ({ "schedule", "easy", "hard", "super-hard" }))
        ->capture_default_str();
    command->add_flag ("--shuffle", args->recipe.shuffle, "Shuffle the samples (the reference does not)");
    command->callback ([args, command] { runTrainContrastive (*args, *command); });
}

} // namespace ictus::cli
