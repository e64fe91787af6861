#include "commands/TrainingLoop.h"
#include "commands/TrainingState.h"
#include "core/Error.h"
#include "core/Threads.h"
#include "support/Checks.h"
#include "support/Interrupt.h"
#include "support/JsonLog.h"
#include "support/Progress.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
using Clock = std::chrono::steady_clock;

struct Run
{
    TrainingTask& task;
    TrainingArgs& args;
    std::shared_ptr<const ConductorDataset> train, val;
    std::unique_ptr<BatchLoader> loader;
    std::unique_ptr<torch::optim::Adam> optimizer;
    std::unique_ptr<WeightAverage> ema;
    torch::Generator gen = at::detail::createCPUGenerator();
    std::unique_ptr<JsonLog> log;
    int64_t step = 0, total = 0;
};

std::shared_ptr<const ConductorDataset> openSplit (const std::string& root, const std::string& split)
{
    auto data = std::make_shared<ConductorDataset> (root, split, BadFolderPolicy::skip);
    for (const auto& problem : data->problems())
        std::fprintf (stderr, "warning: skipped %s\n", problem.c_str());
    std::printf ("%s: %d clips, %.2f hours\n", data->folder().c_str(), data->size(), data->totalSeconds() / 3600.0);
    return data;
}

LoaderOptions loaderOptions (const TrainingArgs& args, const TrainingTask& task, bool validation)
{
    LoaderOptions o;
    o.readMel = task.needsMel (validation);
    o.sampling.windowSeconds = args.windowSeconds;
    o.sampling.scheme = validation ? SamplingScheme::allChunks : args.scheme;
    o.sampling.shuffle = validation ? false : args.shuffle;
    o.sampling.seed = validation ? 0 : args.seed;
    o.batchSize = args.batch;
    o.dropLast = ! validation;
    o.workers = validation ? 1 : std::max (1, args.workers);
    return o;
}

std::vector<std::pair<std::string, torch::Tensor>> trainableNamed (torch::nn::Module& module)
{
    std::vector<std::pair<std::string, torch::Tensor>> named;
    for (const auto& p : module.named_parameters())
        if (p.value().requires_grad())
            named.emplace_back (p.key(), p.value());
    return named;
}

std::vector<torch::Tensor> valuesOf (const std::vector<std::pair<std::string, torch::Tensor>>& named)
{
    std::vector<torch::Tensor> values;
    for (const auto& entry : named)
        values.push_back (entry.second);
    return values;
}

bool isKeptStep (const TrainingArgs& args, int64_t step)
{
    return args.keepEvery > 0 && step % args.keepEvery == 0;
}

/** run.ictus -> run.step4000.ictus: where --keep-every keeps the checkpoint of a step. */
std::string keptPath (const std::string& out, int64_t step)
{
    auto path = std::filesystem::path (out);
    return path.replace_filename (path.stem().string() + ".step" + std::to_string (step) + path.extension().string()).string();
}

void save (Run& run, bool final)
{
    TrainingState state;
    state.step = run.step;
    state.loader = run.loader->position();
    state.rngState = run.gen.get_state();
    state.optimizer = optimizerBlob (*run.optimizer);
    state.recipe = run.args.recipe;
    nlohmann::json metadata = { { "training", { { "step", run.step }, { "total_steps", run.total }, { "recipe", run.args.recipe },
                                                { "batch", run.args.batch }, { "lr", run.args.lr }, { "lr_decay_from", run.args.lrDecayFrom },
                                                { "lr_final", run.args.lrFinal }, { "window_seconds", run.args.windowSeconds },
                                                { "ema", run.args.ema }, { "seed", run.args.seed }, { "final", final } } } };
    if (run.ema->enabled())
        for (const auto& [name, value] : trainableNamed (run.task.module()))
            state.rawWeights.emplace_back (name, value.detach().clone());
    run.ema->swap(); // the checkpoint's weights are the averaged ones (for inference); the raw ones go in a blob
    auto checkpoint = run.task.checkpoint (metadata);
    storeTrainingState (checkpoint, state);
    saveCheckpoint (run.args.out, checkpoint);
    if (isKeptStep (run.args, run.step))
        saveCheckpoint (keptPath (run.args.out, run.step), checkpoint);
    run.ema->swap();
}

void resume (Run& run)
{
    const auto checkpoint = loadCheckpoint (run.args.out, run.task.kind());
    const auto state = readTrainingState (checkpoint);
    if (state.recipe != run.args.recipe)
        std::fprintf (stderr, "warning: resuming with options that differ from the run's: %s\n", state.recipe.dump().c_str());
    run.task.load (checkpoint);
    if (! state.rawWeights.empty())
    {
        auto named = trainableNamed (run.task.module());
        run.ema->setValues (valuesOf (named));
        torch::NoGradGuard noGrad;
        for (std::size_t i = 0; i < named.size() && i < state.rawWeights.size(); ++i)
            named[i].second.copy_ (state.rawWeights[i].second);
    }
    restoreOptimizer (*run.optimizer, state.optimizer);
    run.gen.set_state (state.rngState);
    run.loader->seek (state.loader);
    run.step = state.step;
    std::printf ("resumed %s at step %lld\n", run.args.out.c_str(), (long long) run.step);
}

std::map<std::string, double> validate (Run& run)
{
    torch::NoGradGuard noGrad;
    LoaderOptions options = loaderOptions (run.args, run.task, true);
    BatchLoader loader (run.val, options);
    auto gen = at::detail::createCPUGenerator (12345);
    std::map<std::string, double> sums;
    const int64_t batches = std::min<int64_t> (run.args.valBatches, loader.batchesPerEpoch());
    for (int64_t i = 0; i < batches; ++i)
        for (const auto& [name, value] : run.task.step (loader.next(), gen, false))
            sums["val_" + name] += value / double (batches);
    run.task.module().train();
    return sums;
}

void logValidation (Run& run)
{
    auto val = validate (run);
    std::string line = "step " + std::to_string (run.step) + " validation:";
    for (const auto& [name, value] : val)
        line += " " + name + " " + std::to_string (value);
    std::printf ("%s\n", line.c_str());
    val["step"] = double (run.step);
    run.log->write (val);
}

// The rate of optimizer step number `step` (1 = the first) of a run of `total` steps (setUp checked lrDecayFrom < total).
double learningRateAt (const TrainingArgs& args, int64_t step, int64_t total)
{
    if (args.lrDecayFrom < 0 || step <= args.lrDecayFrom)
        return args.lr;
    const double done = double (step - args.lrDecayFrom) / double (total - args.lrDecayFrom);
    return args.lr + (args.lrFinal - args.lr) * done;
}

double currentLearningRate (torch::optim::Optimizer& optimizer)
{
    return static_cast<torch::optim::AdamOptions&> (optimizer.param_groups().front().options()).lr();
}

void setLearningRate (torch::optim::Optimizer& optimizer, double lr)
{
    for (auto& group : optimizer.param_groups())
        static_cast<torch::optim::AdamOptions&> (group.options()).lr (lr);
}

void logStep (Run& run, const std::map<std::string, double>& terms, double seconds, Progress& progress)
{
    const auto wait = run.loader->waitStats();
    nlohmann::json record = { { "step", run.step }, { "lr", currentLearningRate (*run.optimizer) }, { "data_wait", wait.waitFraction() },
                              { "samples_per_s", seconds > 0 ? run.args.batch * run.args.logEvery / seconds : 0.0 } };
    for (const auto& [name, value] : terms)
        record[name] = value;
    run.log->write (record);
    run.loader->resetWaitStats();
    char status[96];
    std::snprintf (status, sizeof status, "loss %.5f wait %.0f%%", terms.at ("loss"), wait.waitFraction() * 100.0);
    progress.update (double (run.step), status);
}

void setUp (Run& run)
{
    auto& args = run.args;
    check (! args.data.empty() && ! args.out.empty(), "--data and --out are required");
    if (args.device != "cpu") // refused rather than silently trained on the CPU
        throw Error ("--device " + args.device + (torch::cuda::is_available()
                                                      ? ": the trainer runs on the CPU only so far (use --device cpu)"
                                                      : ": this libtorch build has no CUDA device (Debian's libtorch is CPU-only)"));
    std::printf ("threads: %d\n", setThreadCount (args.threads));
    run.train = openSplit (args.data, "train");
    if (fs::is_directory (fs::path (args.data) / "val"))
        run.val = openSplit (args.data, "val");
    run.task.attachData (*run.train, run.val.get());
    run.loader = std::make_unique<BatchLoader> (run.train, loaderOptions (args, run.task, false));
    run.total = args.steps > 0 ? args.steps : std::max<int64_t> (1, args.epochs) * run.loader->batchesPerEpoch();
    if (args.lrDecayFrom >= run.total)
        throw Error ("--lr-decay-from " + std::to_string (args.lrDecayFrom) + ": the decay must start before the run's last step, "
                     + std::to_string (run.total));
    run.optimizer = std::make_unique<torch::optim::Adam> (run.task.trainableParameters(), torch::optim::AdamOptions (args.lr));
    run.ema = std::make_unique<WeightAverage> (valuesOf (trainableNamed (run.task.module())), args.ema);
    run.gen.set_current_seed (args.seed);
    const bool resuming = args.resume && fs::exists (args.out);
    if (resuming)
        resume (run);
    run.log = std::make_unique<JsonLog> (args.out + ".log.jsonl", resuming);
}
} // namespace

void addTrainingOptions (CLI::App& c, TrainingArgs& a)
{
    c.add_option ("--data", a.data, "Dataset root in ConductorMotion100 layout (train/, val/)")->required()->check (CLI::ExistingDirectory);
    c.add_option ("--out", a.out, "The checkpoint to write (also the periodic and resume checkpoint)")->required();
    c.add_flag ("--resume", a.resume, "Continue the run saved in --out exactly where it stopped");
    c.add_option ("--batch", a.batch, "Batch size")->check (positive())->capture_default_str();
    c.add_option ("--lr", a.lr, "Adam learning rate")->check (positive())->capture_default_str();
    c.add_option ("--lr-decay-from", a.lrDecayFrom, "Step after which the learning rate falls linearly to --lr-final at the last step (default: constant)")
        ->check (nonNegative());
    c.add_option ("--lr-final", a.lrFinal, "The learning rate of the last step with --lr-decay-from")->check (nonNegative())->capture_default_str();
    c.add_option ("--steps", a.steps, "Optimizer steps (0: use --epochs)")->check (nonNegative());
    c.add_option ("--epochs", a.epochs, "Epochs (when --steps is 0)")->check (nonNegative());
    c.add_option ("--window", a.windowSeconds, "Training window in seconds")->check (positive())->capture_default_str();
    c.add_option ("--clip", a.clip, "Gradient-norm clipping")->capture_default_str();
    c.add_option ("--ema", a.ema, "EMA decay of the weights (0 = off, e.g. 0.999)")->check (between (0.0, 0.99999));
    c.add_option ("--checkpoint-every", a.checkpointEvery, "Steps between checkpoints")->check (positive())->capture_default_str();
    c.add_option ("--keep-every", a.keepEvery, "Also keep the checkpoint of every multiple of this step, as OUT.stepN.ictus, to choose a step by its results")
        ->check (nonNegative());
    c.add_option ("--val-every", a.valEvery, "Steps between validation passes")->check (positive())->capture_default_str();
    c.add_option ("--val-batches", a.valBatches, "Batches per validation pass")->check (positive())->capture_default_str();
    c.add_option ("--log-every", a.logEvery, "Steps between log lines")->check (positive())->capture_default_str();
    c.add_option ("--seed", a.seed, "Seed of the data order and the noise")->capture_default_str();
    c.add_option ("--workers", a.workers, "Data loading threads")->check (positive())->capture_default_str();
    c.add_option ("--threads", a.threads, "libtorch intra-op threads (0 = all cores)")->check (nonNegative());
    c.add_option ("--device", a.device, "cpu or cuda")->check (CLI::IsMember ({ "cpu", "cuda" }))->capture_default_str();
}

void runTraining (TrainingTask& task, TrainingArgs& args)
{
    Run run { task, args };
    setUp (run);
    installInterruptHandlers();
    Progress progress ("train", double (run.total), { "steps" });
    auto params = task.trainableParameters();
    auto last = Clock::now();
    ScopedBlasThreading blasFirst; // measured: diffusion steps 0.77 -> 2.0 per s, contrastive 0.52 -> 0.61
    while (run.step < run.total && ! interruptRequested())
    {
        const auto batch = run.loader->next();
        run.optimizer->zero_grad();
        setLearningRate (*run.optimizer, learningRateAt (args, run.step + 1, run.total));
        const auto terms = task.step (batch, run.gen, true);
        if (args.clip > 0)
            torch::nn::utils::clip_grad_norm_ (params, args.clip);
        run.optimizer->step();
        run.ema->update();
        ++run.step;
        if (run.step % args.logEvery == 0 || run.step == run.total)
        {
            logStep (run, terms, std::chrono::duration<double> (Clock::now() - last).count(), progress);
            last = Clock::now();
        }
        if (run.val && (run.step % args.valEvery == 0 || run.step == run.total))
            logValidation (run);
        if ((run.step % args.checkpointEvery == 0 || isKeptStep (args, run.step)) && run.step < run.total)
            save (run, false);
    }
    save (run, run.step >= run.total);
    progress.finish();
    std::printf ("%s %s at step %lld/%lld\n", interruptRequested() ? "interrupted: saved" : "saved", args.out.c_str(),
                 (long long) run.step, (long long) run.total);
}

} // namespace ictus::cli
