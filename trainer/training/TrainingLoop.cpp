#include "training/TrainingLoop.h"
#include "training/TrainingState.h"
#include "ictus/Error.h"
#include "models/ConfigJson.h"
#include "core/Format.h"
#include "core/Threads.h"
#include "distributed/GradientSync.h"
#include "distributed/SyncBatchNorm.h"
#include "support/Checks.h"
#include "support/Interrupt.h"
#include "support/JsonLog.h"
#include "support/Progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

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
    std::unique_ptr<World> world;
    std::unique_ptr<GradientSync> sync;
    int64_t step = 0, total = 0;
    std::optional<Checkpoint> checkedCheckpoint; ///< rank 0's, read and checked before the data (checkResumeEarly)

    Run (TrainingTask& t, TrainingArgs& a) : task (t), args (a) {}

    bool isMain() const { return world->isMain(); }
    int64_t globalBatch() const { return int64_t (args.batch) * world->size(); }
};

std::shared_ptr<const ConductorDataset> openSplit (const std::string& root, const std::string& split)
{
    auto data = std::make_shared<ConductorDataset> (root, split, BadFolderPolicy::skip);
    for (const auto& problem : data->problems())
        std::fprintf (stderr, "warning: skipped %s\n", problem.c_str());
    std::printf ("%s: %d clips, %.2f hours\n", data->folder().c_str(), data->size(), data->totalSeconds() / 3600.0);
    return data;
}

LoaderOptions loaderOptions (const TrainingArgs& args, const TrainingTask& task, bool validation, const World& world)
{
    LoaderOptions o;
    o.readMel = task.needsMel (validation);
    o.sampling.windowSeconds = args.windowSeconds;
    o.sampling.scheme = validation ? SamplingScheme::allChunks : args.scheme;
    o.sampling.shuffle = validation ? false : args.shuffle;
    o.sampling.seed = validation ? 0 : args.seed;
    o.batchSize = validation ? args.batch * world.size() : args.batch; // validation: the global batch, on rank 0
    o.dropLast = ! validation;
    o.workers = validation ? 1 : std::max (1, args.workers);
    o.shards = validation ? 1 : world.size(); // rank 0 alone validates
    o.shard = validation ? 0 : world.rank();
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
    return (args.keepEvery > 0 && step % args.keepEvery == 0)
           || std::find (args.keepAt.begin(), args.keepAt.end(), step) != args.keepAt.end();
}

} // namespace

std::string keptPath (const std::string& out, int64_t step)
{
    auto path = std::filesystem::path (out);
    return path.replace_filename (path.stem().string() + ".step" + std::to_string (step) + path.extension().string())
        .string();
}

namespace
{

/** A sum of every tensor of the module in double: equal on ranks whose weights are equal. */
double moduleDigest (torch::nn::Module& module, bool trainable)
{
    double digest = 0.0;
    for (const auto& p : module.parameters())
        if (p.requires_grad() == trainable)
            digest += p.to (torch::kFloat64).abs().sum().item<double>();
    if (! trainable)
        for (const auto& b : module.buffers())
            if (b.is_floating_point())
                digest += b.to (torch::kFloat64).abs().sum().item<double>();
    return digest;
}

void save (Run& run, bool final)
{
    TrainingState state;
    state.step = run.step;
    state.loader = run.loader->position();
    state.rngState = run.gen.get_state();
    state.optimizer = optimizerBlob (*run.optimizer);
    state.recipe = run.args.recipe;
    nlohmann::json metadata = { { "training",
                                  { { "step", run.step },
                                    { "total_steps", run.total },
                                    { "recipe", run.args.recipe },
                                    { "batch", run.args.batch },
                                    { "lr", run.args.lr },
                                    { "lr_decay_from", run.args.lrDecayFrom },
                                    { "lr_final", run.args.lrFinal },
                                    { "window_seconds", run.args.windowSeconds },
                                    { "ema", run.args.ema },
                                    { "seed", run.args.seed },
                                    { "final", final },
                                    { "world_size", run.world->size() } } } };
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

/** The saved loader position, moved to the same item of its epoch when the run's global batch (batch x processes)
    differs from the saved one's; the loader refuses a position of other data or settings. */
LoaderPosition positionForThisRun (const Run& run, const Checkpoint& checkpoint, const LoaderPosition& saved)
{
    const auto& training = checkpoint.metadata.value ("training", nlohmann::json::object());
    const int64_t savedGlobal = int64_t (configInt (training, "batch", run.args.batch, checkpoint.path))
                                * configInt (training, "world_size", 1, checkpoint.path);
    if (savedGlobal == run.globalBatch() || run.loader->fingerprintFor (savedGlobal) != saved.fingerprint)
        return saved;
    const auto moved = run.loader->positionOfItem (saved.epoch, saved.batch * savedGlobal);
    std::printf ("resuming with a global batch of %lld instead of %lld: epoch %lld from item %lld\n",
                 (long long) run.globalBatch(), (long long) savedGlobal, (long long) moved.epoch,
                 (long long) (moved.batch * run.globalBatch()));
    return moved;
}

/** Checks that the ranks' weights still agree, then rank 0 saves. */
void saveFromMain (Run& run, bool final)
{
    run.world->requireClose ("trained weights", moduleDigest (run.task.module(), true), 1e-12);
    if (run.isMain())
        save (run, final);
}

double learningRateAt (const TrainingArgs& args, int64_t step, int64_t total);

/** "key: A in the run, B now" for each leaf where saved and now differ, keys joined by dots. */
void listDifferences (const nlohmann::json& saved, const nlohmann::json& now, const std::string& key,
                      std::vector<std::string>& out)
{
    if (saved.is_object() && now.is_object())
    {
        std::set<std::string> keys;
        for (const auto& [k, v] : saved.items())
            keys.insert (k);
        for (const auto& [k, v] : now.items())
            keys.insert (k);
        for (const auto& k : keys)
            listDifferences (saved.value (k, nlohmann::json()), now.value (k, nlohmann::json()),
                             key.empty() ? k : key + "." + k, out);
    }
    else if (saved != now)
        out.push_back (key + ": " + (saved.is_null() ? "none" : saved.dump()) + " in the run, "
                       + (now.is_null() ? "none" : now.dump()) + " now");
}

/** Refuses a resume that would not continue the run: another learning rate at the step reached, seed, window, EMA
    or fixed recipe key (TrainingArgs::fixedRecipe), or fewer steps than it has made; names the other changed options
   (another music-encoder file too) in a warning. */
void checkResumable (const Run& run, const Checkpoint& checkpoint, const TrainingState& state)
{
    const auto& a = run.args;
    const auto training = checkpoint.metadata.value ("training", nlohmann::json::object());
    const nlohmann::json now = { { "ema", a.ema }, { "seed", a.seed }, { "window_seconds", a.windowSeconds } };
    std::vector<std::string> refused, changed;
    for (const auto& [key, value] : now.items())
        if (training.contains (key) && training[key] != value)
            listDifferences (training[key], value, key, refused);
    // The schedule may change what is to come (a constant run resumed into a decay), not the rate it has reached.
    auto saved = a;
    saved.lr = training.value ("lr", a.lr);
    saved.lrDecayFrom = training.value ("lr_decay_from", a.lrDecayFrom);
    saved.lrFinal = training.value ("lr_final", a.lrFinal);
    const auto savedTotal = training.value ("total_steps", run.total);
    const double before = learningRateAt (saved, state.step, savedTotal),
                 after = learningRateAt (a, state.step, run.total);
    if (std::abs (before - after) > 1e-9 * std::max (std::abs (before), std::abs (after)))
        refused.push_back ("the learning rate at step " + std::to_string (state.step) + ": " + formatNumber (before, 9)
                           + " in the run, " + formatNumber (after, 9) + " now (--lr, --lr-decay-from, --lr-final and "
                           + "--steps set it)");
    else
        listDifferences ({ { "lr", saved.lr }, { "lr_decay_from", saved.lrDecayFrom }, { "lr_final", saved.lrFinal } },
                         { { "lr", a.lr }, { "lr_decay_from", a.lrDecayFrom }, { "lr_final", a.lrFinal } }, "",
                         changed);
    auto savedRecipe = state.recipe, nowRecipe = a.recipe; // the encoder's file hash is named on its own below
    const auto encoderOf = [] (nlohmann::json& recipe)
    {
        std::string hash;
        if (recipe.is_object() && recipe.contains ("music_encoder_sha256"))
            hash = recipe["music_encoder_sha256"].get<std::string>(), recipe.erase ("music_encoder_sha256");
        return hash;
    };
    const auto savedEncoder = encoderOf (savedRecipe), nowEncoder = encoderOf (nowRecipe);
    for (const auto& key : a.fixedRecipe)
        if (savedRecipe.is_object() && nowRecipe.is_object())
        {
            listDifferences (savedRecipe.value (key, nlohmann::json()), nowRecipe.value (key, nlohmann::json()), key,
                             refused);
            savedRecipe.erase (key), nowRecipe.erase (key);
        }
    listDifferences (savedRecipe, nowRecipe, "", changed);
    if (! savedEncoder.empty() && ! nowEncoder.empty() && savedEncoder != nowEncoder) // a stripped copy differs too
        changed.push_back ("music encoder: another file than the run's (sha256 " + savedEncoder.substr (0, 12)
                           + " in the run, " + nowEncoder.substr (0, 12)
                           + " now): its features are the new file's from here on");
    if (state.step > run.total)
        refused.push_back ("steps: the run has made " + std::to_string (state.step) + ", more than the "
                           + std::to_string (run.total) + " asked");
    if (! refused.empty())
    {
        std::string list;
        for (const auto& r : refused)
            list += (list.empty() ? "" : "; ") + r;
        throw Error (a.out, "--resume would not continue this run (" + list
                                + "): give the options it was started with, or start a new run in another --out");
    }
    for (const auto& c : changed)
        std::fprintf (stderr, "warning: resuming with an option changed: %s\n", c.c_str());
}

/** Rank 0 checks a resume of a run of --steps before the music is cached (minutes on a large split) and every rank
    refuses with its reason, instead of waiting out --dist-timeout for a rank 0 that stopped. A run of epochs knows
    its length only from the data: it is checked as it resumes. Every resuming rank makes the one broadcast, rank 0
    deciding (the ranks' options may differ: checkJob names that later). Rank 0 keeps the checkpoint for resume. */
void checkResumeEarly (Run& run)
{
    const std::string later = "(checked as it resumes)";
    std::string verdict; // rank 0's: empty when it would continue the run, `later`, or the refusal
    if (run.isMain() && (run.args.steps <= 0 || run.args.lrDecayFrom >= run.args.steps)) // the latter refused below
        verdict = later;
    else if (run.isMain())
        try
        {
            run.total = run.args.steps;
            run.checkedCheckpoint = loadCheckpoint (run.args.out, run.task.kind());
            checkResumable (run, *run.checkedCheckpoint, readTrainingState (*run.checkedCheckpoint));
        }
        catch (const Error& e)
        {
            verdict = e.what();
        }
        catch (const std::exception& e) // a damaged checkpoint's JSON or tensors
        {
            verdict = run.args.out + ": cannot be resumed: " + e.what();
        }
    verdict = run.world->broadcastText (verdict, "rank 0's resume check");
    if (! verdict.empty() && verdict != later)
        throw Error (verdict);
}

void resume (Run& run)
{
    const bool checked = run.checkedCheckpoint.has_value();
    const auto checkpoint =
        checked ? std::move (*run.checkedCheckpoint) : loadCheckpoint (run.args.out, run.task.kind());
    run.checkedCheckpoint.reset();
    const auto state = readTrainingState (checkpoint);
    if (! checked)
        checkResumable (run, checkpoint, state);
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
    run.loader->seek (positionForThisRun (run, checkpoint, state.loader));
    run.step = state.step;
    std::printf ("resumed %s at step %lld\n", run.args.out.c_str(), (long long) run.step);
}

std::map<std::string, double> validate (Run& run)
{
    torch::NoGradGuard noGrad;
    LoaderOptions options = loaderOptions (run.args, run.task, true, *run.world);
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

// The rate of optimizer step number `step` (1 = the first) of a run of `total` steps (setUp checked lrDecayFrom <
// total).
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

/** The terms averaged over the ranks (every rank calls this at the same steps). */
std::map<std::string, double> averageTerms (Run& run, std::map<std::string, double> terms)
{
    if (! run.world->options().distributed())
        return terms;
    std::vector<torch::Tensor> values { torch::zeros ({ int64_t (terms.size()) }, torch::kFloat32) };
    int64_t i = 0;
    for (const auto& entry : terms)
        values[0][i++] = float (entry.second);
    run.world->sum (values, "the logged losses");
    i = 0;
    for (auto& entry : terms)
        entry.second = values[0][i++].item<double>() / run.world->size();
    return terms;
}

void logStep (Run& run, const std::map<std::string, double>& terms, double seconds, Progress& progress)
{
    const auto wait = run.loader->waitStats();
    nlohmann::json record = { { "step", run.step },
                              { "lr", currentLearningRate (*run.optimizer) },
                              { "data_wait", wait.waitFraction() },
                              { "samples_per_s",
                                seconds > 0 ? double (run.globalBatch() * run.args.logEvery) / seconds : 0.0 } };
    if (run.world->options().distributed())
        record["allreduce_s"] = run.sync->lastSeconds();
    for (const auto& [name, value] : terms)
        record[name] = value;
    run.log->write (record);
    run.loader->resetWaitStats();
    char status[96];
    std::snprintf (status, sizeof status, "loss %.5f wait %.0f%%", terms.at ("loss"), wait.waitFraction() * 100.0);
    progress.update (double (run.step), status);
}

/** What every rank must agree on before the first step. */
std::string runDescription (const Run& run)
{
    const auto& a = run.args;
    return nlohmann::json ({ { "recipe", a.recipe },
                             { "kind", run.task.kind() },
                             { "batch", a.batch },
                             { "lr", a.lr },
                             { "lr_final", a.lrFinal },
                             { "lr_decay_from", a.lrDecayFrom },
                             { "clip", a.clip },
                             { "ema", a.ema },
                             { "seed", a.seed },
                             { "steps", run.total },
                             { "window", a.windowSeconds },
                             { "data", std::to_string (run.loader->fingerprint()) } })
        .dump();
}

/** Refuses to start a job whose ranks run different commands, on different data or with different frozen weights
    (before rank 0 resumes: its checkpoint's buffers are not the others'). */
void checkJob (Run& run)
{
    run.world->requireSame ("command and data", runDescription (run));
    run.world->requireClose ("frozen weights (--music-encoder)", moduleDigest (run.task.module(), false), 0.0);
}

/** Rank 0's weights, buffers, averages, optimizer state, step and data position on every rank. */
void shareStart (Run& run, bool resuming)
{
    auto& world = *run.world;
    std::vector<torch::Tensor> state;
    for (const auto& p : run.task.module().parameters())
        state.push_back (p.detach());
    for (const auto& b : run.task.module().buffers())
        state.push_back (b);
    for (const auto& v : run.ema->values())
        state.push_back (v);
    world.broadcast (state, "rank 0's weights");
    if (! resuming)
        return;
    run.step = std::stoll (world.broadcastText (std::to_string (run.step), "the step"));
    const auto position =
        LoaderPosition::fromString (world.broadcastText (run.loader->position().toString(), "the data position"));
    const auto optimizer = world.broadcastText (optimizerBlob (*run.optimizer), "the optimizer state");
    if (! world.isMain())
    {
        restoreOptimizer (*run.optimizer, optimizer);
        run.loader->seek (position);
    }
}

void setUp (Run& run)
{
    auto& args = run.args;
    check (! args.data.empty() && ! args.out.empty(), "--data and --out are required");
    if (args.device != "cpu") // refused rather than silently trained on the CPU
        throw Error ("--device " + args.device
                     + (torch::cuda::is_available()
                            ? ": the trainer runs on the CPU only so far (use --device cpu)"
                            : ": this libtorch build has no CUDA device (Debian's libtorch is CPU-only)"));
    run.world = std::make_unique<World> (resolveWorld (args.world));
    const auto& place = run.world->options();
    const int threads = args.threads > 0 ? args.threads : std::max (1, hardwareThreads() / place.localSize);
    std::printf ("threads: %d%s\n", setThreadCount (threads),
                 place.distributed() ? (" per process, " + std::to_string (place.size) + " processes").c_str() : "");
    if (! args.resume && fs::exists (args.out))
        throw Error (args.out, "holds a run already: --resume continues it; to start anew, remove it or give "
                               "another --out");
    const bool resuming =
        run.world->broadcastText (args.resume && fs::exists (args.out) ? "resume" : "fresh", "whether to resume")
        == "resume";
    if (resuming)
        checkResumeEarly (run);
    run.train = openSplit (args.data, "train");
    if (fs::is_directory (fs::path (args.data) / "val"))
        run.val = openSplit (args.data, "val");
    else if (run.world->isMain())
        std::printf ("%s has no val split: no validation passes\n", args.data.c_str());
    run.task.attachData (*run.train, run.val.get());
    run.loader = std::make_unique<BatchLoader> (run.train, loaderOptions (args, run.task, false, *run.world));
    run.total = args.steps > 0 ? args.steps : std::max<int64_t> (1, args.epochs) * run.loader->batchesPerEpoch();
    if (args.lrDecayFrom >= run.total)
        throw Error ("--lr-decay-from " + std::to_string (args.lrDecayFrom)
                     + ": the decay must start before the run's last step, " + std::to_string (run.total));
    run.optimizer =
        std::make_unique<torch::optim::Adam> (run.task.trainableParameters(), torch::optim::AdamOptions (args.lr));
    run.ema = std::make_unique<WeightAverage> (valuesOf (trainableNamed (run.task.module())), args.ema);
    run.gen.set_current_seed (args.seed);
    if (place.distributed())
        checkJob (run);
    if (resuming && run.isMain())
        resume (run);
    else if (args.resume && run.isMain())
        std::printf ("nothing to resume in %s: a new run\n", args.out.c_str());
    if (place.distributed())
        shareStart (run, resuming);
    run.sync = std::make_unique<GradientSync> (*run.world, run.task.trainableParameters());
    if (place.distributed())
        std::printf ("data parallel: %d processes, global batch %lld, gradients of %.2f M parameters in %d "
                     "all-reduce%s per step\n",
                     place.size, (long long) run.globalBatch(), double (run.sync->parameterCount()) / 1e6,
                     run.sync->bucketCount(), run.sync->bucketCount() == 1 ? "" : "s");
    if (run.isMain())
    {
        makeFolderFor (args.out); // --out may name a folder not made yet, as generate's --out may
        run.log = std::make_unique<JsonLog> (args.out + ".log.jsonl", resuming);
    }
}
} // namespace

void runTraining (TrainingTask& task, TrainingArgs& args)
{
    Run run { task, args };
    setUp (run);
    SyncBatchNormScope syncedNorms (*run.world); // the encoders' BatchNorms see the global batch, as in one process
    installInterruptHandlers();
    Progress progress ("train", double (run.total), { "steps" }, run.isMain() ? stderr : nullptr);
    progress.startFrom (double (run.step)); // a resumed run's rate counts its own steps
    auto params = task.trainableParameters();
    auto last = Clock::now();
    ScopedBlasThreading blasFirst; // measured: diffusion steps 0.77 -> 2.0 per s, contrastive 0.52 -> 0.61
    bool stop = interruptRequested();
    while (run.step < run.total && ! stop)
    {
        const auto batch = run.loader->next();
        run.optimizer->zero_grad();
        setLearningRate (*run.optimizer, learningRateAt (args, run.step + 1, run.total));
        task.beforeStep (run.step);
        auto terms = task.step (batch, run.gen, true);
        stop = run.sync->average (interruptRequested()); // every rank stops after the same step
        if (args.clip > 0)
            torch::nn::utils::clip_grad_norm_ (params, args.clip);
        run.optimizer->step();
        run.ema->update();
        ++run.step;
        if (run.step % args.logEvery == 0 || run.step == run.total)
        {
            terms = averageTerms (run, terms);
            if (run.isMain())
                logStep (run, terms, std::chrono::duration<double> (Clock::now() - last).count(), progress);
            last = Clock::now();
        }
        if (run.val && run.isMain() && (run.step % args.valEvery == 0 || run.step == run.total))
            logValidation (run);
        if ((run.step % args.checkpointEvery == 0 || isKeptStep (args, run.step)) && run.step < run.total)
            saveFromMain (run, false);
    }
    saveFromMain (run, run.step >= run.total);
    const bool interrupted = stop && run.step < run.total; // every rank's verdict, as the loop's
    if (interrupted)
        progress.update (double (run.step)); // the line ends at the step saved, not at the run's last
    progress.finish (interrupted ? "interrupted" : "");
    std::printf ("%s %s at step %lld/%lld\n", interrupted ? "interrupted: saved" : "saved", args.out.c_str(),
                 (long long) run.step, (long long) run.total);
    if (interrupted)
        throw CLI::RuntimeError (128 + SIGINT); // as a shell reports Ctrl-C: a script tells it from a finished run
}

} // namespace ictus::cli
