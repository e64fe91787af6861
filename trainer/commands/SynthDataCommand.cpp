// `ictus synth-data`: a synthetic dataset in ConductorMotion100's layout (procedural music and conductor).
#include "commands/Commands.h"
#include "support/Checks.h"
#include "support/Progress.h"
#include "synth/SynthData.h"

#include <cstdio>
#include <mutex>

namespace ictus::cli
{

namespace
{
void runSynthData (synth::SynthOptions options)
{
    const auto counts = synth::splitCounts (options.hours);
    Progress progress ("synth-data", double (counts[0] + counts[1] + counts[2]), { "clips" });
    std::mutex lock;
    options.progress = [&] (const synth::SynthProgress& p)
    {
        std::lock_guard<std::mutex> guard (lock);
        progress.update (p.done, p.folder);
    };
    const auto summary = synth::generateDataset (options);
    progress.finish();
    std::printf ("wrote %s: train %d, val %d, test %d folders of 60 s in %.1f s\n", options.outDir.c_str(),
                 summary.train, summary.val, summary.test, summary.seconds);
}
} // namespace

void addSynthDataCommand (CLI::App& app)
{
    auto* command = app.add_subcommand (
        "synth-data", "Write a synthetic dataset in ConductorMotion100's layout (procedural orchestra and conductor)");
    auto options = std::make_shared<synth::SynthOptions>();
    command->add_option ("--out", options->outDir, "Dataset root to write (train/ val/ test/)")->required();
    command->add_option ("--hours", options->hours, "Hours of data (one 60 s folder per minute, 90/5/5 split)")
        ->check (positive())
        ->capture_default_str();
    command->add_option ("--seed", options->seed, "Seed: the dataset is a function of it")
        ->check (seedValue())
        ->capture_default_str();
    command->add_option ("--threads", options->threads, "Worker threads (0 = all cores)")->check (nonNegative());
    command->add_flag ("--audio", options->keepAudio, "Also write each folder's rendered audio (audio.wav)");
    command
        ->add_option (
            "--soundfont", options->soundFonts,
            "General MIDI soundfont (.sf2/.sf3); give it several times to draw one per clip (default: those of "
            "FluidR3_GM, TimGM6mb and MuseScore_General_Full that are installed)")
        ->check (CLI::ExistingFile)
        ->allow_extra_args (false)
        ->capture_default_str();
    command->callback ([options] { runSynthData (*options); });
}

} // namespace ictus::cli
