#include "commands/Commands.h"
#include "commands/HtmlReport.h"
#include "api/Conductor.h"
#include "audio/MelSpectrogram.h"
#include "core/AtomicFile.h"
#include "core/Error.h"
#include "core/Format.h"
#include "core/Threads.h"
#include "data/BeatFile.h"
#include "data/Presentation.h"
#include "beats/Beats.h"
#include "GltfExporter.h"
#include "RawExporter.h"
#include "VideoExporter.h"
#include "support/Checks.h"
#include "support/Progress.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>
#include <utility>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
struct GenerateArgs
{
    std::string audio, model, out, beats;
    GenerateOptions options;
    double start = 0.0, duration = 0.0;
    Presentation presentation;
    bool gltf = false, mp4 = false, beatFlash = true, report = false;
    std::string reportAudio = "link"; ///< --report-audio: link (a path relative to the report) or embed
    std::pair<float, float> guidanceInterval { 0.0f, 1.0f }; ///< --guidance-interval LOW HIGH
    bool guidanceGiven = false; ///< --guidance on the command line (else suggestedGuidance where the model allows it)
    int width = 1280, height = 720, threads = 0;
};

/** The mel of [start, start + duration) of the piece, read block by block: only the excerpt's 22.05 kHz mono is
    ever held (an hour: 318 MB; the whole decoded stereo file would be 1.27 GB more). */
MelFrames melOfExcerpt (const GenerateArgs& args)
{
    const auto y = loadExcerptForMel (args.audio, args.start, args.duration);
    if (melFrameCount (y.size()) < 1)
        throw Error (args.audio, "nothing to conduct: the audio ends before --start " + formatNumber (args.start) + " s");
    warnIfAudioEndsEarly (args.audio, args.start, args.duration, y.size() / double (layout::sampleRate));
    return melSpectrogram (y);
}

Motion generateMotion (Conductor& conductor, const MelFrames& mel, const GenerateArgs& args)
{
    const double seconds = mel.frames / double (layout::melFps);
    Progress progress ("generating", seconds, { "s of music", 1 });
    auto motion = conductor.generate (mel, args.options, [&] (double f) { progress.update (f * seconds); });
    progress.finish();
    return presentMotion (motion, args.presentation);
}

void writeOutputs (const Motion& motion, const MelFrames& mel, const Conductor& conductor, const GenerateArgs& args)
{
    fs::create_directories (args.out);
    const auto stem = (fs::path (args.out) / fs::path (args.audio).stem()).string();
    exportNpy (stem + ".npy", motion);
    exportJson (stem + ".json", motion);
    std::printf ("wrote %s.npy and %s.json (%d frames, %.1f s)\n", stem.c_str(), stem.c_str(), motion.frames, motion.seconds());
    const auto grid = args.report || (args.mp4 && args.beatFlash) ? conductor.followedBeats (mel, args.options) : BeatGrid {};
    const auto& followed = grid.seconds;
    if (args.report)
    {
        if (! followed.empty())
            writeTextAtomically (stem + ".beats.txt", "# beats the model followed: seconds from the audio's start, place in the bar (1 = downbeat)\n"
                                                      + formatBeatList (shiftedBeats (grid, args.start, 0.0)));
        const ReportMusic music { args.audio, args.start, args.reportAudio == "embed" };
        const auto bc = writeBeatReport (stem + ".report.html", stem + ".beats.svg", fs::path (args.audio).filename().string(), mel, motion, followed, music);
        std::printf ("wrote %s.report.html and %s.beats.svg (beat consistency music->motion %.3f, motion->music %.3f to the beat tracker's beats",
                     stem.c_str(), stem.c_str(), bc.tracker.musicToMotion.score, bc.tracker.motionToMusic.score);
        if (! followed.empty())
            std::printf ("; %.3f / %.3f to the %zu beats the model followed, written to %s.beats.txt for --beats", bc.followed.musicToMotion.score, bc.followed.motionToMusic.score, followed.size(), stem.c_str());
        std::printf (")\n");
    }
    if (args.gltf)
    {
        GltfOptions options;
        options.modelId = conductor.modelId();
        options.sourceAudio = fs::path (args.audio).filename().string();
        exportGltf (stem + ".glb", motion, options);
        std::printf ("wrote %s.glb\n", stem.c_str());
    }
    if (args.mp4)
    {
        VideoOptions options;
        options.width = args.width;
        options.height = args.height;
        options.title = fs::path (args.audio).filename().string();
        if (args.beatFlash) // the beats conducted (given or found by the model), else the reference tracker's
            options.beatTimes = followed.empty() ? musicBeats (mel).seconds : followed;
        Progress progress ("video", double (motion.frames), { "frames" });
        ExportControl control;
        control.progress = [&] (double f) { progress.update (f * motion.frames); };
        exportVideoWithAudioFile (stem + ".mp4", motion, args.audio, options, control, args.start); // the music re-read as encoded
        progress.finish();
        std::printf ("wrote %s.mp4", stem.c_str());
        if (args.beatFlash)
            std::printf (" (flashing on the %zu beats %s)", options.beatTimes.size(), followed.empty() ? "of the beat tracker" : "the model followed");
        std::printf ("\n");
    }
}

/** With --beats: the file's beats, moved to the excerpt's start, become the beats the model follows. */
void useBeatFile (GenerateArgs& args, const Conductor& conductor)
{
    if (args.beats.empty())
        return;
    if (! conductor.info().followsBeats)
        throw Error (args.beats, "this model does not follow beats, so --beats would change nothing", "a model trained with --beat-phase or --bar-phase (as the bundled one)", conductor.modelId());
    args.options.beats = shiftedBeats (readBeatFile (args.beats), -args.start, -1.0);
    if (args.options.beats.seconds.size() < 2)
        throw Error (args.beats, "fewer than two beats after --start", "beats after " + formatNumber (args.start) + " s", std::to_string (args.options.beats.seconds.size()));
    std::printf ("following %zu beats of %s%s\n", args.options.beats.seconds.size(), args.beats.c_str(), args.options.beats.hasBars() ? " and their bars" : " (the bars found by the model)");
}

void runGenerate (GenerateArgs& args)
{
    setThreadCount (args.threads);
    auto conductor = loadConductor (args.model);
    std::tie (args.options.guidanceLow, args.options.guidanceHigh) = args.guidanceInterval;
    if (! args.guidanceGiven)
        args.options.guidance = defaultGuidance (conductor->info());
    const auto mel = melOfExcerpt (args);
    useBeatFile (args, *conductor);
    std::printf ("model %s, guidance %g, %s; %d mel frames (%.1f s of music)\n", conductor->modelId().c_str(),
                 double (args.options.guidance), args.options.bfloat16 && nativeBfloat16() ? "bfloat16 stylization" : "float32",
                 mel.frames, mel.frames / 90.0);
    writeOutputs (generateMotion (*conductor, mel, args), mel, *conductor, args);
}
} // namespace

void addGenerateCommand (CLI::App& app)
{
    auto* command = app.add_subcommand ("generate", "Conduct a piece of music: motion as .npy and .json, and optionally .glb and .mp4");
    auto args = std::make_shared<GenerateArgs>();
    command->add_option ("--audio", args->audio, "Any audio file FFmpeg reads")->required()->check (CLI::ExistingFile);
    command->add_option ("--model", args->model, "An Ictus diffusion checkpoint (default: the bundled model)");
    command->add_option ("--out", args->out, "Folder to write the results to")->required();
    command->add_option ("--steps", args->options.steps, "DDIM steps (1..1000)")->check (between (1, 1000))->capture_default_str();
    command->add_option ("--guidance-interval", args->guidanceInterval, "Guide only the steps whose t / 1000 lies in [LOW, HIGH] (default 0 1: all); 0 0.5 gave nearly all of guidance 2's beat consistency with less FGD and a quarter less work on the bundled model")->check (between (0.0f, 1.0f));
    command->add_option ("--guidance", args->options.guidance, "Classifier-free guidance scale (1 = none; default 2 for a model trained for guidance, as the bundled one, else 1)");
    command->add_option ("--eta", args->options.eta, "DDIM eta (0 = deterministic)")->check (between (0.0, 1.0))->capture_default_str();
    command->add_option ("--seed", args->options.seed, "Random seed")->capture_default_str();
    command->add_option ("--overlap", args->options.overlapFrames, "Motion frames each window shares with the one before (0 = a quarter of the window)")->check (nonNegative());
    command->add_flag ("!--free-framing", args->options.holdFraming, "Frame each window as the model draws it (default: one camera across the piece, each window's body at the size of all the motion before it)");
    command->add_flag ("!--float32", args->options.bfloat16, "Float32 throughout, as the reference (default: the denoiser's largest products in bfloat16 where the CPU does them natively, ~20 % faster)");
    command->add_option ("--beats", args->beats, "Follow these beats instead of finding them: one per line, seconds from the audio's start and optionally the beat's place in its bar (\"12.48 1\": a downbeat); Audacity label exports too")->check (CLI::ExistingFile);
    command->add_option ("--start", args->start, "Start of the excerpt in seconds")->check (nonNegative());
    command->add_option ("--duration", args->duration, "Length of the excerpt in seconds (0 = to the end)")->check (nonNegative());
    command->add_flag ("--smooth,!--no-smooth", args->presentation.smooth, "Savitzky-Golay smoothing (window 19, order 5) of the motion, as the reference renders it and the plugin shows it (on by default)");
    command->add_flag ("--hold-limbs,!--no-hold-limbs", args->presentation.holdLimbs, "Arms and face at their mean lengths in every frame (after smoothing), as the glTF's rigid rig shows them (on by default)");
    command->add_flag ("--gltf", args->gltf, "Also write a glTF 2.0 animation (.glb)");
    command->add_flag ("--mp4", args->mp4, "Also write an MP4 video with the music");
    command->add_flag ("--report", args->report, "Also write the music-beat versus motion-beat timeline (.beats.svg) and an HTML page to watch (.report.html, works offline): the conductor with the music, the beats with a playhead, the wrists' trajectories and both beat consistencies");
    command->add_option ("--report-audio", args->reportAudio, "How the report plays the music: link (the audio file by its path relative to the report) or embed (the whole file inside the page, 4/3 its size)")->check (CLI::IsMember ({ "link", "embed" }))->capture_default_str();
    command->add_flag ("!--no-beat-flash", args->beatFlash, "No flash on the beats in the video (the beats the model follows, given or found; the beat tracker's for a model without beat phase)");
    command->add_option ("--width", args->width, "Video width")->check (between (16, 7680));
    command->add_option ("--height", args->height, "Video height")->check (between (16, 4320));
    command->add_option ("--threads", args->threads, "libtorch intra-op threads (0 = all cores)")->check (nonNegative());
    command->callback ([args, command]
    {
        args->guidanceGiven = command->count ("--guidance") > 0;
        runGenerate (*args);
    });
}

} // namespace ictus::cli
