#include "commands/Commands.h"
#include "report/HtmlReport.h"
#include "beats/Beats.h"
#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/Threads.h"
#include "data/BeatFile.h"
#include "ictus/Conductor.h"
#include "GltfExporter.h"
#include "RawExporter.h"
#include "VideoExporter.h"
#include "support/Checks.h"
#include "support/Progress.h"

#include <nlohmann/json.hpp>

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
    Request request;
    bool gltf = false, mp4 = false, beatFlash = true, report = false;
    std::string reportAudio = "link"; ///< --report-audio: link (a path relative to the report) or embed
    std::pair<float, float> guidanceInterval { 0.0f, 1.0f }; ///< --guidance-interval LOW HIGH
    float guidance = 1.0f;                                   ///< --guidance, when given (else the model's default)
    int steps = defaultSteps;                                ///< --steps, when given (else the model's default)
    int width = 1280, height = 720, threads = 0;
};

void writeReport (const std::string& stem, const Music& music, const Result& result, const GenerateArgs& args)
{
    const auto& followed = result.beats.seconds;
    const bool given = ! args.beats.empty() && sameFile (args.beats, stem + ".beats.txt");
    if (given) // the --beats file itself: kept whole, not cut to this excerpt's beats
        std::printf ("%s.beats.txt is the --beats file: left as it is\n", stem.c_str());
    if (! followed.empty() && ! given)
        writeTextAtomically (stem + ".beats.txt", "# beats the model followed: seconds from the audio's start, place "
                                                  "in the bar (1 = downbeat)\n"
                                                      + formatBeatList (shiftedBeats (result.beats, music.start, 0.0)));
    const ReportMusic audio { args.audio, music.start, args.reportAudio == "embed" };
    const auto bc =
        writeBeatReport (stem + ".report.html", stem + ".beats.svg", fs::path (args.audio).filename().string(),
                         music.mel, result.motion, followed, audio);
    std::printf ("wrote %s.report.html and %s.beats.svg (", stem.c_str(), stem.c_str());
    if (std::isnan (bc.tracker.musicToMotion.score) || std::isnan (bc.tracker.motionToMusic.score))
        std::printf ("beat consistency not measurable: too few beats in %d frames of motion", result.motion.frames);
    else
        std::printf ("beat consistency music->motion %.3f, motion->music %.3f to the beat tracker's beats",
                     bc.tracker.musicToMotion.score, bc.tracker.motionToMusic.score);
    if (! followed.empty() && ! std::isnan (bc.followed.musicToMotion.score))
        std::printf ("; %.3f / %.3f to the %zu beats the model followed, written to %s.beats.txt for --beats",
                     bc.followed.musicToMotion.score, bc.followed.motionToMusic.score, followed.size(), stem.c_str());
    std::printf (")\n");
}

void writeVideo (const std::string& stem, const Music& music, const Result& result, const GenerateArgs& args)
{
    const auto& motion = result.motion;
    VideoOptions options;
    options.width = args.width;
    options.height = args.height;
    options.title = fs::path (args.audio).filename().string();
    if (args.beatFlash) // the beats conducted (given or found by the model), else the reference tracker's
        options.beatTimes = result.beats.seconds.empty() ? musicBeats (music.mel).seconds : result.beats.seconds;
    Progress progress ("video", double (motion.frames), { "frames" });
    ExportControl control;
    control.progress = [&] (double f) { progress.update (f * motion.frames); };
    exportVideoWithAudioFile (stem + ".mp4", motion, args.audio, options, control,
                              music.start); // the music re-read as encoded
    progress.finish();
    std::printf ("wrote %s.mp4", stem.c_str());
    if (args.beatFlash)
        std::printf (" (flashing on the %zu beats %s)", options.beatTimes.size(),
                     result.beats.seconds.empty() ? "of the beat tracker" : "the model followed");
    std::printf ("\n");
}

/** Where the outputs go: --out / the audio's name without its extension. */
std::string outputStem (const GenerateArgs& args)
{
    return (fs::path (args.out) / fs::path (args.audio).stem()).string();
}

/** Every file the run may write, checked before the model is loaded: the folder can be written in, and no output
    is the audio itself (a video input and --mp4 in its own folder would replace the music by the video). */
void checkOutputs (const GenerateArgs& args)
{
    const auto stem = outputStem (args);
    std::vector<std::string> outputs { stem + ".npy", stem + ".json" };
    if (args.report)
        outputs.insert (outputs.end(), { stem + ".beats.txt", stem + ".report.html", stem + ".beats.svg" });
    if (args.gltf)
        outputs.push_back (stem + ".glb");
    if (args.mp4)
        outputs.push_back (stem + ".mp4");
    refuseOverwritingInput (outputs, args.audio, "audio");
    if (! args.beats.empty())
        refuseOverwritingInput ({ stem + ".npy", stem + ".json", stem + ".glb", stem + ".mp4" }, args.beats, "beats");
    checkOutputFolder (args.out);
}

void writeOutputs (const Music& music, const Result& result, const Conductor& conductor, const GenerateArgs& args)
{
    const auto& motion = result.motion;
    fs::create_directories (args.out);
    const auto stem = outputStem (args);
    exportNpy (stem + ".npy", motion);
    nlohmann::json madeBy = { { "generator", "Ictus " ICTUS_VERSION },
                              { "model", conductor.modelId() },
                              { "model_file",
                                fs::path (args.model.empty() ? defaultModelPath() : args.model).filename().string() },
                              { "model_sha256", conductor.modelHash() },
                              { "steps", result.steps },
                              { "guidance", result.guidance },
                              { "seed", args.request.seed },
                              { "audio", fs::path (args.audio).filename().string() },
                              { "start_seconds", music.start },
                              { "smoothed", args.request.smooth },
                              { "limbs_held", args.request.holdLimbs },
                              { "beats_given", ! args.beats.empty() } };
    const auto& r = args.request;
    if (r.guidanceLow != 0.0f || r.guidanceHigh != 1.0f) // written only when limited: other files read as before
        madeBy["guidance_interval"] = { r.guidanceLow, r.guidanceHigh };
    if (! r.alwaysGuided.empty())
        madeBy["always_guided"] = r.alwaysGuided;
    exportJson (stem + ".json", motion, {}, madeBy.dump());
    std::printf ("wrote %s.npy and %s.json (%d frames, %.1f s)\n", stem.c_str(), stem.c_str(), motion.frames,
                 motion.seconds());
    if (args.report)
        writeReport (stem, music, result, args);
    if (args.gltf)
    {
        GltfOptions options;
        options.modelId = conductor.modelId();
        options.sourceAudio = fs::path (args.audio).filename().string();
        options.startSeconds = music.start;
        options.beatSeconds = result.beats.seconds;
        exportGltf (stem + ".glb", motion, options);
        std::printf ("wrote %s.glb\n", stem.c_str());
    }
    if (args.mp4)
        writeVideo (stem, music, result, args);
}

/** " (in its weights)" for a distilled model, with where it was folded in when not at every step; else empty. */
std::string foldedText (const ConductorInfo& info)
{
    if (info.foldedGuidance == 1.0f)
        return {};
    if (info.foldedLow == 0.0f && info.foldedHigh == 1.0f)
        return " (in its weights)";
    std::string text =
        " (in its weights, at t / T in [" + formatNumber (info.foldedLow) + ", " + formatNumber (info.foldedHigh) + "]";
    for (std::size_t i = 0; i < info.foldedAlwaysGuided.size(); ++i)
        text += (i == 0 ? " and keypoints " : " ") + std::to_string (info.foldedAlwaysGuided[i]);
    return text + (info.foldedAlwaysGuided.empty() ? ")" : " at every step)");
}

void runGenerate (GenerateArgs& args)
{
    StageTimes times;
    checkOutputs (args);
    setThreadCount (args.threads);
    auto conductor = Conductor::load (args.model);
    times.mark ("model");
    auto& request = args.request;
    std::tie (request.guidanceLow, request.guidanceHigh) = args.guidanceInterval;
    if (! args.beats.empty())
        request.beats = readBeatFile (args.beats);
    const auto music = Conductor::listen (args.audio, request);
    warnIfAudioEndsEarly (args.audio, request.start, request.duration, music.seconds);
    times.mark ("music");
    std::printf ("model %s, %d steps, guidance %g%s, %s; %d mel frames (%.1f s of music)\n",
                 conductor->modelId().c_str(), conductor->stepsFor (request), double (conductor->guidanceFor (request)),
                 foldedText (conductor->info()).c_str(),
                 request.bfloat16 && nativeBfloat16() ? "bfloat16 stylization" : "float32", music.mel.frames,
                 music.mel.frames / 90.0);
    const double seconds = music.mel.frames / double (layout::melFps);
    Progress progress ("generating", seconds, { "s of music", 1 });
    const auto result = conductor->generate (music, request, [&] (double f) { progress.update (f * seconds); });
    progress.finish();
    times.mark ("conducting");
    if (! args.beats.empty()) // the given beats from the excerpt's start on (those a second before it kept)
        std::printf ("following %zu beats of %s%s\n", result.beats.seconds.size(), args.beats.c_str(),
                     request.beats.hasBars() ? " and their bars" : " (the bars found by the model)");
    writeOutputs (music, result, *conductor, args);
    times.mark ("writing");
    std::printf ("%s\n", times.line().c_str());
}
} // namespace

void addGenerateCommand (CLI::App& app)
{
    auto* command = app.add_subcommand (
        "generate", "Conduct a piece of music: motion as .npy and .json, and optionally .glb and .mp4");
    auto args = std::make_shared<GenerateArgs>();
    command->add_option ("--audio", args->audio, "Any audio file FFmpeg reads")->required()->check (CLI::ExistingFile);
    command->add_option ("--model", args->model, "An Ictus diffusion checkpoint (default: the bundled model)");
    command->add_option ("--out", args->out, "Folder to write the results to")->required();
    command
        ->add_option ("--steps", args->steps,
                      "DDIM steps (1..1000; default 50, or a distilled model's own: the schedule it was distilled for)")
        ->check (between (1, 1000));
    command
        ->add_option ("--guidance-interval", args->guidanceInterval,
                      "Guide only the steps whose t / 1000 lies in [LOW, HIGH] (default 0 1: all); 0 0.5 gave nearly "
                      "all of guidance 2's beat consistency with less FGD and a quarter less work on full.ictus")
        ->check (between (0.0f, 1.0f));
    command
        ->add_option (
            "--always-guided", args->request.alwaysGuided,
            "Keypoints (0-12) guided at every step, outside a limited --guidance-interval too: with "
            "--guidance-interval 0 0.5, 7 9 (left elbow and wrist) keep more of the left hand's reach while the "
            "interval lowers the beat arm")
        ->check (between (0, 12));
    command->add_option ("--guidance", args->guidance,
                         "Classifier-free guidance scale (1 = none; default 2 for a model trained for guidance, as "
                         "full.ictus, else 1; a distilled model, as the bundled one, has its guidance in its weights "
                         "and takes only that value)");
    command->add_option ("--eta", args->request.eta, "DDIM eta (0 = deterministic)")
        ->check (between (0.0, 1.0))
        ->capture_default_str();
    command->add_option ("--seed", args->request.seed, "Random seed (0 .. 2^64 - 1)")
        ->check (seedValue())
        ->capture_default_str();
    command
        ->add_option ("--overlap", args->request.overlapFrames,
                      "Motion frames each window shares with the one before (0 = a quarter of the window)")
        ->check (nonNegative());
    command->add_flag ("!--free-framing", args->request.holdFraming,
                       "Frame each window as the model draws it (default: one camera across the piece, each window's "
                       "body at the size of all the motion before it)");
    command->add_flag ("!--float32", args->request.bfloat16,
                       "Compute as the reference: float32 throughout, in its layout (default: the denoiser's largest "
                       "products in bfloat16 where the CPU does them natively, ~20 % faster, and the music encoder in "
                       "channels-last layout, twice as fast)");
    command
        ->add_option ("--beats", args->beats,
                      "Follow these beats instead of finding them: one per line, seconds from the audio's start and "
                      "optionally the beat's place in its bar (\"12.48 1\": a downbeat); Audacity label exports too")
        ->check (CLI::ExistingFile);
    command->add_option ("--start", args->request.start, "Start of the excerpt in seconds")->check (nonNegative());
    command->add_option ("--duration", args->request.duration, "Length of the excerpt in seconds (0 = to the end)")
        ->check (nonNegative());
    command->add_flag ("--smooth,!--no-smooth", args->request.smooth,
                       "Savitzky-Golay smoothing (window 19, order 5) of the motion, as the reference renders it and "
                       "the plugin shows it (on by default)");
    command->add_flag ("--hold-limbs,!--no-hold-limbs", args->request.holdLimbs,
                       "Arms and face at their mean lengths in every frame (after smoothing), as the glTF's rigid rig "
                       "shows them (on by default)");
    command->add_flag ("--gltf", args->gltf, "Also write a glTF 2.0 animation (.glb)");
    command->add_flag ("--mp4", args->mp4, "Also write an MP4 video with the music");
    command->add_flag ("--report", args->report,
                       "Also write the music-beat versus motion-beat timeline (.beats.svg) and an HTML page to watch "
                       "(.report.html, works offline): the conductor with the music, the beats with a playhead, the "
                       "wrists' trajectories and both beat consistencies");
    command
        ->add_option ("--report-audio", args->reportAudio,
                      "How the report plays the music: link (the audio file by its path relative to the report) or "
                      "embed (the whole file inside the page, 4/3 its size)")
        ->check (CLI::IsMember ({ "link", "embed" }))
        ->capture_default_str();
    command->add_flag ("!--no-beat-flash", args->beatFlash,
                       "No flash on the beats in the video (the beats the model follows, given or found; the beat "
                       "tracker's for a model without beat phase)");
    command->add_option ("--width", args->width, "Video width (even)")->check (evenBetween (16, 7680));
    command->add_option ("--height", args->height, "Video height (even)")->check (evenBetween (16, 4320));
    command->add_option ("--threads", args->threads, "libtorch intra-op threads (0 = all cores)")
        ->check (nonNegative());
    command->callback (
        [args, command]
        {
            if (command->count ("--guidance") > 0)
                args->request.guidance = args->guidance;
            if (command->count ("--steps") > 0)
                args->request.steps = args->steps;
            runGenerate (*args);
        });
}

} // namespace ictus::cli
