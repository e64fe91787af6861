// `ictus beats`: the beats and bars of any recording, as the bundled model finds them for conducting, written as a
// beat list, Audacity labels and a MIDI tempo map (and an HTML page of them over the waveform).
#include "report/BeatsReport.h"
#include "commands/Commands.h"
#include "ictus/Conductor.h"
#include "audio/MelSpectrogram.h"
#include "ictus/Error.h"
#include "core/Format.h"
#include "core/Threads.h"
#include "data/BeatFile.h"
#include "BeatExporter.h"
#include "support/Checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
struct BeatsArgs
{
    std::string audio, model, out;
    double start = 0.0, duration = 0.0;
    bool report = false;
    int threads = 0;
};

/** "4/4 (12 bars), 3/4 (2 bars)": the meters of the grid's bars, most bars first. */
std::string meters (const BeatGrid& g)
{
    if (! g.hasBars())
        return "no bars";
    std::map<int, int> bars; // beats per bar -> bars of it
    for (std::size_t i = 0; i < g.seconds.size(); ++i)
        if (g.indexInBar[i] == 0)
            ++bars[g.beatsPerBar[i]];
    std::vector<std::pair<int, int>> count; // (bars, beats per bar), most bars first
    for (const auto& [beats, n] : bars)
        count.push_back ({ n, beats });
    std::sort (count.rbegin(), count.rend());
    std::string out;
    for (const auto& [bars, beats] : count)
        out += (out.empty() ? "" : ", ") + std::to_string (beats) + " beats a bar (" + std::to_string (bars) + " bars)";
    return out.empty() ? "no whole bar" : out;
}

double medianTempo (const BeatGrid& g)
{
    std::vector<double> periods;
    for (std::size_t i = 1; i < g.seconds.size(); ++i)
        periods.push_back (g.seconds[i] - g.seconds[i - 1]);
    std::nth_element (periods.begin(), periods.begin() + std::ptrdiff_t (periods.size() / 2), periods.end());
    return 60.0 / periods[periods.size() / 2];
}

void runBeats (const BeatsArgs& args)
{
    setThreadCount (args.threads);
    auto conductor = Conductor::load (args.model);
    if (! conductor->info().followsBeats)
        throw Error (args.model.empty() ? defaultModelPath() : args.model, "this model does not find beats",
                     "a model with a beat network (as the bundled one)", conductor->modelId());
    const auto samples = loadExcerptForMel (args.audio, args.start, args.duration);
    if (melFrameCount (samples.size()) < 1)
        throw Error (args.audio, "no beats to find: the audio ends before --start " + formatNumber (args.start) + " s");
    warnIfAudioEndsEarly (args.audio, args.start, args.duration, samples.size() / double (layout::sampleRate));
    float peak = 0.0f;
    for (float v : samples)
        peak = std::max (peak, std::abs (v));
    if (peak < 1e-4f) // -80 dBFS: digital silence or dither (the mel is relative to the loudest frame: it cannot tell)
        throw Error (args.audio,
                     "no beats to find: the audio is silent (its loudest sample "
                         + (peak > 0.0f ? "at " + formatNumber (20.0 * std::log10 (peak), 3) + " dBFS)" : "is 0)"));
    const auto grid = shiftedBeats (conductor->followedBeats (melSpectrogram (samples), Request {}), args.start, 0.0);
    if (grid.seconds.size() < 2)
        throw Error (args.audio, "fewer than two beats found", "music with a beat",
                     std::to_string (grid.seconds.size()) + " beats");
    fs::create_directories (args.out);
    const auto stem = (fs::path (args.out) / fs::path (args.audio).stem()).string();
    const auto paths =
        exportBeats (stem, grid,
                     "# beats of " + fs::path (args.audio).filename().string() + " found by " + conductor->modelId()
                         + ": seconds from the audio's start, place in the bar (1 = downbeat)\n");
    std::printf ("%zu beats from %.2f s to %.2f s, median tempo %.1f BPM, %s\n", grid.seconds.size(),
                 grid.seconds.front(), grid.seconds.back(), medianTempo (grid), meters (grid).c_str());
    for (const auto& p : paths)
        std::printf ("wrote %s\n", p.c_str());
    if (args.report)
    {
        writeBeatsPage (stem + ".beats.html", fs::path (args.audio).filename().string(), samples, layout::sampleRate,
                        args.start, grid);
        std::printf ("wrote %s.beats.html\n", stem.c_str());
    }
}
} // namespace

void addBeatsCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("beats", "Find the beats and bars of a recording as the model conducts them: a "
                                                 "beat list, Audacity labels and a MIDI tempo map for a DAW");
    auto args = std::make_shared<BeatsArgs>();
    command->add_option ("--audio", args->audio, "Any audio file FFmpeg reads")->required()->check (CLI::ExistingFile);
    command->add_option ("--out", args->out, "Folder to write NAME.beats.txt, NAME.labels.txt and NAME.tempo.mid to")
        ->required();
    command->add_option ("--model", args->model, "A model with a beat network (default: the bundled model)");
    command
        ->add_option ("--start", args->start, "Start of the excerpt in seconds (the files keep the audio's own times)")
        ->check (nonNegative());
    command->add_option ("--duration", args->duration, "Length of the excerpt in seconds (0 = to the end)")
        ->check (nonNegative());
    command->add_flag ("--report", args->report,
                       "Also write NAME.beats.html: the beats and the tempo over the waveform");
    command->add_option ("--threads", args->threads, "libtorch intra-op threads (0 = all cores)")
        ->check (nonNegative());
    command->callback ([args] { runBeats (*args); });
}

} // namespace ictus::cli
