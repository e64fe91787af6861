// `ictus evaluate`: MSE, FGD, Beat Consistency, Diversity and SE of a model, baselines and reference rows.
#include "commands/Commands.h"
#include "report/Evaluation.h"
#include "report/HtmlReport.h"
#include "core/AtomicFile.h"
#include "core/Format.h"
#include "ictus/Error.h"
#include "RawExporter.h"
#include "support/Checks.h"

#include <cctype>
#include <cstdio>
#include <filesystem>

namespace ictus::cli
{

namespace
{
struct EvaluateArgs
{
    EvaluationSettings settings;
    std::string json, report, log, motions;
};

/** A system's folder under --motions: its row number and name, letters and digits with dashes between. */
std::string systemFolder (std::size_t row, const std::string& name)
{
    std::string folder = std::to_string (row) + "-";
    for (const char c : name)
        if (std::isalnum (static_cast<unsigned char> (c)))
            folder += c;
        else if (folder.back() != '-')
            folder += '-';
    return folder.back() == '-' ? folder.substr (0, folder.size() - 1) : folder;
}

/** Every system's motion of every clip as <dir>/<row>-<system>/<clip>.npy, as evaluated (before scoring). */
void writeMotions (const Evaluation& e, const std::string& dir)
{
    for (std::size_t row = 0; row < e.systems.size(); ++row)
    {
        const auto folder = std::filesystem::path (dir) / systemFolder (row, e.systems[row].name);
        std::filesystem::create_directories (folder);
        for (std::size_t clip = 0; clip < e.clipNames.size(); ++clip)
            exportNpy ((folder / (e.clipNames[clip] + ".npy")).string(), e.systems[row].motions[clip]);
    }
    std::printf ("wrote the motions of %zu systems x %zu clips to %s\n", e.systems.size(), e.clipNames.size(),
                 dir.c_str());
}

void runEvaluate (const EvaluateArgs& args)
{
    for (const auto& file : { args.json, args.report })
        if (! file.empty())
            checkOutputFolder (folderOf (file)); // before the evaluation's minutes, not after
    if (! args.motions.empty())
        checkOutputFolder (args.motions);
    const auto evaluation = evaluate (args.settings);
    const auto& s = evaluation.settings;
    std::printf ("%s/%s: %zu clips, %s protocol, seed %llu, features %s\n", s.data.c_str(), s.split.c_str(),
                 evaluation.clipNames.size(), s.protocol.c_str(), (unsigned long long) s.seed, s.features.c_str());
    std::fputs (metricTable (evaluation).c_str(), stdout);
    for (const auto& system : evaluation.systems)
        if (! system.file.empty())
            std::printf ("%s: %s (sha256 %.12s)%s\n", system.name.c_str(), system.file.c_str(), system.sha256.c_str(),
                         system.metrics.contains ("steps")
                             ? (", " + formatNumber (system.metrics["steps"].get<double>()) + " steps, guidance "
                                + formatNumber (system.metrics["guidance"].get<double>()))
                                   .c_str()
                             : "");
    if (! args.json.empty())
    {
        makeFolderFor (args.json);
        writeTextAtomically (args.json, evaluationJson (evaluation).dump (2) + '\n');
        std::printf ("wrote %s\n", args.json.c_str());
    }
    if (! args.motions.empty())
        writeMotions (evaluation, args.motions);
    if (! args.report.empty())
    {
        makeFolderFor (args.report);
        writeHtmlReport (args.report, evaluation, args.log);
        std::printf ("wrote %s\n", args.report.c_str());
    }
}
} // namespace

void addEvaluateCommand (CLI::App& app)
{
    auto* command =
        app.add_subcommand ("evaluate", "Evaluate a model with MSE, FGD, Beat Consistency, Diversity and SE");
    auto args = std::make_shared<EvaluateArgs>();
    auto& s = args->settings;
    command->add_option ("--data", s.data, "Dataset root in ConductorMotion100 layout")
        ->required()
        ->check (CLI::ExistingDirectory);
    command->add_option ("--split", s.split, "Split to evaluate")->capture_default_str();
    command->add_option ("--model", s.model, "The diffusion checkpoint to evaluate")->check (CLI::ExistingFile);
    command->add_option ("--baseline", s.baselines, "More systems (diffusion or M2S-GAN checkpoints); repeatable")
        ->check (CLI::ExistingFile);
    command->add_option ("--features", s.features, "The ST-GCN feature extractor (an m2snet checkpoint)")
        ->required()
        ->check (CLI::ExistingFile);
    command->add_option ("--protocol", s.protocol, "paper (the reference's evaluation, quirks included) or corrected")
        ->check (CLI::IsMember ({ "paper", "corrected" }))
        ->capture_default_str();
    command
        ->add_option ("--steps", s.steps,
                      "DDIM steps (default 50, or a distilled model's own; the paper protocol's reference uses 1000)")
        ->check (between (1, 1000));
    command
        ->add_option (
            "--guidance", s.guidance,
            "Guidance scale (default: as generate, 2 for a model trained for guidance such as full.ictus, "
            "1 under --protocol paper; a distilled model, as the bundled one, conducts at the guidance in its "
            "weights and takes no other)")
        ->check (between (0.0f, 20.0f));
    command
        ->add_option ("--guidance-interval", s.guidanceInterval,
                      "Guide only the steps whose t / 1000 lies in [LOW, HIGH] (default 0 1: all)")
        ->check (between (0.0f, 1.0f));
    command
        ->add_option ("--always-guided", s.alwaysGuided,
                      "Keypoints (0-12) guided at every step, outside --guidance-interval too (as generate's)")
        ->check (between (0, 12));
    command->add_flag ("!--float32", s.bfloat16,
                       "Generate as the reference computes: float32 throughout, in its layout (default: bfloat16 "
                       "stylization products where the CPU has them, the music encoder in channels-last layout)");
    command->add_option ("--seed", s.seed, "Seed of generation and of the Diversity pairs")
        ->check (seedValue())
        ->capture_default_str();
    command
        ->add_option ("--overlap", s.overlap,
                      "Motion frames each window shares with the one before (0 = a quarter of the window)")
        ->check (nonNegative());
    command
        ->add_option ("--fgd-floor", s.fgdFloorDraws,
                      "Also score this many random draws of as many ground-truth clips from the other splits: the FGD "
                      "of the data's own motion at this number of clips (its noise floor)")
        ->check (nonNegative());
    command->add_option ("--clips", s.clips, "Evaluate only the first N clips (0 = all)")->check (nonNegative());
    command->add_flag ("!--estimated-beats", s.trueBeats,
                       "Corrected protocol: always track the music's beats, even where truth.json has them");
    command->add_flag ("--condition-on-true-beats", s.conditionOnTruth,
                       "Beat-phase models follow each clip's truth.json beats instead of finding them: what a perfect "
                       "beat source would reach");
    command->add_flag (
        "--smooth", s.presented,
        "Also score each generated system as generate presents it: smoothed (Savitzky-Golay 19/5) and limbs held");
    command->add_flag ("!--no-hold-limbs", s.presentation.holdLimbs, "With --smooth: smoothing only, limbs not held");
    command->add_flag ("--skip-bad-clips", s.skipBadClips,
                       "Evaluate the split's valid clips when some folders are not clips (default: refuse the split), "
                       "naming the others in a warning and the JSON's skipped_clips");
    command->add_option ("--json", args->json, "Write the results as JSON");
    command->add_option ("--motions", args->motions,
                         "Also write every system's motion of every clip as DIR/<row>-<system>/<clip>.npy");
    command->add_option ("--report", args->report, "Write a self-contained HTML report");
    command->add_option ("--log", args->log, "A training log (.log.jsonl) whose loss curves go into the report")
        ->check (CLI::ExistingFile);
    command->add_option ("--threads", s.threads, "libtorch intra-op threads (0 = all cores)")->check (nonNegative());
    command->callback ([args] { runEvaluate (*args); });
}

} // namespace ictus::cli
