// `ictus distill`: progressive distillation (Salimans and Ho 2022) of a diffusion model into a few-step student
// with the teacher's guidance folded in (diffusion/Distillation.h). Round r's student takes half the steps of its
// teacher; the student kept at the end of each round (OUT.stepN.ictus) teaches the next. Every kept checkpoint is a
// normal Ictus model that generates with its own schedule.
#include "commands/Commands.h"
#include "core/Format.h"
#include "core/Sha256.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "diffusion/Distillation.h"
#include "diffusion/FeatureCache.h"
#include "ictus/Conductor.h"
#include "ictus/Error.h"
#include "support/Checks.h"
#include "training/TrainingLoop.h"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <tuple>
#include <utility>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
struct DistillArgs
{
    TrainingArgs run;
    std::string model;             ///< the teacher
    int studentSteps = 8;          ///< the last round's student
    int rounds = 3;                ///< the first teacher takes studentSteps x 2^rounds steps
    std::vector<int64_t> roundSteps { 1000 }; ///< optimizer steps per round: one for all, or one for each

    /** The step at which round r (0-based) ends. */
    int64_t roundEnd (int r) const
    {
        int64_t end = 0;
        for (int i = 0; i <= r; ++i)
            end += roundSteps.size() == 1 ? roundSteps[0] : roundSteps[std::size_t (i)];
        return end;
    }
    std::optional<float> guidance; ///< the first teacher's (default: generate's for that model)
    float guidanceGiven = 1.0f;    ///< --guidance, when given
    std::pair<double, double> guidanceInterval { 0.0, 1.0 }; ///< --guidance-interval: the first teacher's steps guided
    std::vector<int> alwaysGuided; ///< --always-guided: the first teacher's keypoints guided at every step
    std::string beatsFrom = "truth";
    bool splitStylization = false; ///< the student in the split stylization (DenoiserConfig::splitStylization)
    bool stepsGiven = false;       ///< --rounds or --student-steps given
};

class DistillTask : public TrainingTask
{
public:
    /** Loads the teacher; a distilled one is converted (args.rounds becomes 1: its own steps, taken once). */
    explicit DistillTask (DistillArgs& a) : args (a)
    {
        const auto checkpoint = loadCheckpoint (args.model, diffusionKind);
        teacherModel = diffusionModelFrom (checkpoint);
        const auto& config = teacherModel->config;
        if (config.distilled)
            prepareConversion (*config.distilled);
        else
        {
            guidance = args.guidance.value_or (config.guidanceTrained ? suggestedGuidance : 1.0f);
            check (guidance == 1.0f || config.guidanceTrained,
                   "--guidance: " + args.model + " was not trained with condition dropout, so its guidance must be 1");
            check (guidance != 1.0f || args.alwaysGuided.empty(),
                   "--always-guided: with guidance 1 nothing is guided (" + args.model + ")");
            schedules = distillationSchedules (
                respacedTimesteps (config.diffusionSteps, args.studentSteps, Spacing::trailing), args.rounds);
            distilled.guidance = guidance;
            std::tie (distilled.guidanceLow, distilled.guidanceHigh) = args.guidanceInterval;
            distilled.alwaysGuided = args.alwaysGuided;
        }
        teacherModel->eval();
        for (auto& p : teacherModel->parameters())
            p.set_requires_grad (false);
        student = diffusionModelFrom (checkpoint); // starts as its teacher
        if (args.splitStylization)
            student = splitStylizationCopy (student);
        student->config.guidanceTrained = false; // one call a step: the guidance is in its weights
        distilled.teacher = fs::path (args.model).filename().string();
        distilled.teacherSha256 = fileSha256 (args.model);
        roundTeacher = Denoiser (student->config.denoiser); // from round 2 the last round's student teaches
        roundTeacher->eval();
        for (auto& p : roundTeacher->parameters())
            p.set_requires_grad (false);
    }

    void attachData (const ConductorDataset& train, const ConductorDataset* val) override
    {
        const auto source = args.beatsFrom == "truth" ? BeatSource::truthWhereKnown : BeatSource::tracked;
        trainFeatures = MusicFeatureCache (teacherModel, train, source);
        if (val != nullptr)
            valFeatures = MusicFeatureCache (teacherModel, *val, source);
        std::printf ("music features cached: %.1f MB\n", double (trainFeatures.bytes() + valFeatures.bytes()) / 1e6);
    }

    /** The length of the teacher's training windows. */
    double trainedSeconds() const { return double (teacherModel->config.trainedFrames) / double (layout::motionFps); }

    bool needsMel (bool) const override { return false; }
    std::vector<torch::Tensor> trainableParameters() override { return student->trainableParameters(); }
    torch::nn::Module& module() override { return *student; }
    std::string kind() const override { return diffusionKind; }
    void load (const Checkpoint& c) override { loadModule (*student, c); }

    void beforeStep (int64_t done) override
    {
        int r = 0;
        while (r + 1 < args.rounds && done >= args.roundEnd (r))
            ++r;
        if (r == round)
            return;
        round = r;
        if (r > 0) // the student kept at the end of the last round
            loadModule (*roundTeacher, loadCheckpoint (keptPath (args.run.out, args.roundEnd (r - 1)), diffusionKind),
                        "denoiser.");
        if (r == 0 && converting)
            std::printf ("one round: the split stylization learns the %zu steps of %s\n", schedules[1].size(),
                         args.model.c_str());
        else if (r == 0)
            std::printf ("round 1 of %d: %zu steps from a teacher of %zu (guidance %g%s)\n", args.rounds,
                         schedules[1].size(), schedules[0].size(), double (guidance), intervalText().c_str());
        else
            std::printf ("round %d of %d: %zu steps from a teacher of %zu (the last round's student)\n", r + 1,
                         args.rounds, schedules[std::size_t (r) + 1].size(), schedules[std::size_t (r)].size());
    }

    std::map<std::string, double> step (const Batch& batch, torch::Generator&, bool training) override
    {
        const auto frames = batch.motion.size (1);
        const auto x0 = student->normalizeMotion (batch.motion.view ({ batch.motion.size (0), frames, 26 }));
        const auto features = (training ? trainFeatures : valFeatures).batch (batch.windows, int (frames));
        DistillationTeacher teacher;
        teacher.denoiser = round == 0 ? &teacherModel->denoiser : &roundTeacher;
        teacher.guidance = round == 0 ? guidance : 1.0;
        if (round == 0)
        {
            std::tie (teacher.guidanceLow, teacher.guidanceHigh) = args.guidanceInterval;
            teacher.alwaysGuided = args.alwaysGuided;
        }
        teacher.timesteps = schedules[std::size_t (round)];
        SampleDraws draws (batch.keys);
        auto terms = distillationStep (student->denoiser, student->diffusion, x0, features,
                                       schedules[std::size_t (round) + 1], teacher, draws);
        if (training)
            terms.total.backward();
        return { { "loss", terms.total.item<double>() },
                 { "mse", terms.mse.item<double>() },
                 { "round", double (round + 1) } };
    }

    Checkpoint checkpoint (const nlohmann::json& metadata) override
    {
        distilled.timesteps = schedules[std::size_t (std::max (round, 0)) + 1];
        student->config.distilled = distilled;
        auto m = metadata;
        m["distillation"] = { { "teacher", distilled.teacher },
                              { "converted", converting },
                              { "teacher_sha256", distilled.teacherSha256 },
                              { "guidance", distilled.guidance },
                              { "round", std::max (round, 0) + 1 },
                              { "rounds", args.rounds },
                              { "steps", distilled.timesteps.size() },
                              { "teacher_steps", schedules.front().size() } };
        if (distilled.guidanceLow != 0.0 || distilled.guidanceHigh != 1.0)
            m["distillation"]["guidance_interval"] = { distilled.guidanceLow, distilled.guidanceHigh };
        if (! distilled.alwaysGuided.empty())
            m["distillation"]["always_guided"] = distilled.alwaysGuided;
        return makeDiffusionCheckpoint (student, m);
    }

private:
    /** ", guided at t / T in [LOW, HIGH]" for an interval that is not every step (and ", keypoints K ... at every
        step" for always-guided ones), else empty. */
    std::string intervalText() const
    {
        const auto [low, high] = args.guidanceInterval;
        if (low == 0.0 && high == 1.0)
            return {};
        std::string text = ", guided at t / T in [" + formatNumber (low) + ", " + formatNumber (high) + "]";
        if (! args.alwaysGuided.empty())
        {
            text += ", keypoints";
            for (int k : args.alwaysGuided)
                text += " " + std::to_string (k);
            text += " at every step";
        }
        return text;
    }

    /** A distilled teacher is only converted: the student takes its steps, unguided, in the split stylization. */
    void prepareConversion (const DistilledSampling& teacherSampling)
    {
        check (args.splitStylization,
               args.model
                   + " is itself distilled: distil its teacher with more rounds, or give --split-stylization to "
                     "convert it (one round at its own steps)");
        check (! teacherModel->config.denoiser.splitStylization,
               args.model + " is distilled and in the split stylization already: nothing to convert");
        check (! args.stepsGiven && ! args.guidance && args.guidanceInterval == std::pair (0.0, 1.0)
                   && args.alwaysGuided.empty(),
               "distill: converting " + args.model
                   + " keeps its own steps and guidance (no --rounds, --student-steps, "
                     "--guidance, --guidance-interval or --always-guided)");
        converting = true;
        args.rounds = 1;
        args.studentSteps = static_cast<int> (teacherSampling.timesteps.size());
        guidance = 1.0f; // the teacher's guidance is already in its weights
        schedules = { teacherSampling.timesteps, teacherSampling.timesteps };
        distilled.guidance = teacherSampling.guidance;
        distilled.guidanceLow = teacherSampling.guidanceLow, distilled.guidanceHigh = teacherSampling.guidanceHigh;
        distilled.alwaysGuided = teacherSampling.alwaysGuided;
    }

    DistillArgs& args;
    bool converting = false;
    DiffusionModel teacherModel { nullptr }, student { nullptr };
    Denoiser roundTeacher { nullptr };
    float guidance = 1.0f;
    std::vector<std::vector<int64_t>> schedules;
    DistilledSampling distilled;
    MusicFeatureCache trainFeatures, valFeatures;
    int round = -1;
};

void runDistill (DistillArgs& a, CLI::App& command)
{
    check (command.count ("--steps") == 0 && command.count ("--epochs") == 0,
           "distill: the run's length is --rounds x --round-steps (not --steps or --epochs)");
    check (a.run.ema == 0.0, "distill: no moving average (each round's student teaches the next as trained)");
    a.stepsGiven = command.count ("--rounds") > 0 || command.count ("--student-steps") > 0;
    check (a.guidanceInterval.first <= a.guidanceInterval.second, "--guidance-interval: LOW must not exceed HIGH, got "
                                                                      + formatNumber (a.guidanceInterval.first) + " "
                                                                      + formatNumber (a.guidanceInterval.second));
    check (a.alwaysGuided.empty() || a.guidanceInterval != std::pair (0.0, 1.0),
           "--always-guided: every step is guided already; it needs a limited --guidance-interval");
    torch::manual_seed (a.run.seed);
    DistillTask task (a); // a distilled teacher makes it one round
    check (a.roundSteps.size() == 1 || int (a.roundSteps.size()) == a.rounds,
           "distill: --round-steps takes one count for every round or one for each of the " + std::to_string (a.rounds)
               + " rounds, got " + std::to_string (a.roundSteps.size()));
    a.run.steps = a.roundEnd (a.rounds - 1);
    for (int r = 0; r < a.rounds; ++r)
        a.run.keepAt.push_back (a.roundEnd (r)); // each round's student is kept: it teaches the next
    if (command.count ("--window") == 0)
        a.run.windowSeconds = task.trainedSeconds(); // the teacher's window: the position table it learned
    a.run.recipe = { { "stage", "distill" },
                     { "teacher", fs::path (a.model).filename().string() },
                     { "student_steps", a.studentSteps },
                     { "split_stylization", a.splitStylization },
                     { "rounds", a.rounds },
                     { "round_steps",
                       a.roundSteps.size() == 1 ? nlohmann::json (a.roundSteps[0]) : nlohmann::json (a.roundSteps) },
                     { "guidance", a.guidance ? nlohmann::json (*a.guidance) : nlohmann::json ("the model's default") },
                     { "beat_phase_from", a.beatsFrom },
                     { "spacing", "trailing" },
                     { "weighting", "truncated SNR" } };
    if (command.count ("--guidance-interval") > 0) // only when given: runs before it resume with their recipe
        a.run.recipe["guidance_interval"] = { a.guidanceInterval.first, a.guidanceInterval.second };
    if (! a.alwaysGuided.empty()) // likewise
        a.run.recipe["always_guided"] = a.alwaysGuided;
    a.run.fixedRecipe = { "guidance", "guidance_interval", "always_guided" }; // what the first round's teacher taught
    runTraining (task, a.run);
}
} // namespace

void addDistillCommand (CLI::App& app)
{
    auto* command = app.add_subcommand (
        "distill", "Distil a diffusion model into a few-step student (progressive distillation, guidance folded in)");
    auto args = std::make_shared<DistillArgs>();
    addTrainingOptions (*command, args->run);
    args->run.lr = 1e-4;
    args->run.batch = 16;
    command->get_option ("--lr")->default_str ("0.0001");
    command->get_option ("--batch")->default_str ("16");
    command->add_option ("--model", args->model, "The teacher: an Ictus diffusion model")
        ->required()
        ->check (CLI::ExistingFile);
    command
        ->add_option ("--student-steps", args->studentSteps,
                      "The steps of the last round's student (trailing schedule from t = 999)")
        ->check (between (1, 500))
        ->capture_default_str();
    command
        ->add_option ("--rounds", args->rounds,
                      "Rounds of halving: the first teacher takes student-steps x 2^rounds steps")
        ->check (between (1, 8))
        ->capture_default_str();
    command
        ->add_option ("--round-steps", args->roundSteps,
                      "Optimizer steps per round: one count for every round, or one for each (3000,1200,1200)")
        ->delimiter (',')
        ->check (positive())
        ->capture_default_str();
    command->add_option ("--guidance", args->guidanceGiven,
                         "The first teacher's guidance scale, folded into the student (default: as generate, 2 for a "
                         "model trained for guidance)");
    command
        ->add_option ("--guidance-interval", args->guidanceInterval,
                      "Fold in the first teacher's guidance only at the steps whose t / 1000 lies in [LOW, HIGH] (as "
                      "generate's --guidance-interval; default 0 1: every step)")
        ->check (between (0.0, 1.0));
    command
        ->add_option ("--always-guided", args->alwaysGuided,
                      "Fold in the first teacher's guidance at these keypoints (0-12) at every step, outside "
                      "--guidance-interval too (as generate's --always-guided)")
        ->check (between (0, 12));
    command->add_flag ("--split-stylization", args->splitStylization,
                       "The student in the split stylization: the music's part of each scale and shift computed once "
                       "per window, not at every step. A distilled --model is converted at its own steps in one round");
    command
        ->add_option ("--beat-phase-from", args->beatsFrom,
                      "A beat-phase model's condition from truth (truth.json where a clip has it) or tracker")
        ->check (CLI::IsMember ({ "truth", "tracker" }))
        ->capture_default_str();
    command->callback (
        [args, command]
        {
            if (command->count ("--guidance") > 0)
                args->guidance = args->guidanceGiven;
            runDistill (*args, *command);
        });
}

} // namespace ictus::cli
