// `ictus render`: motion that already exists (generate's .npy or .json, a ConductorMotion100 clip's motion.npy, the
// plugin's export, another model's output) written as video, glTF, a report page or another raw layout.
#include "commands/Commands.h"
#include "report/HtmlReport.h"
#include "beats/Beats.h"
#include "data/BeatFile.h"
#include "ictus/Conductor.h"
#include "ictus/Error.h"
#include "ictus/Presentation.h"
#include "ExportControl.h"
#include "GltfExporter.h"
#include "MotionReader.h"
#include "RawExporter.h"
#include "VideoExporter.h"
#include "support/Checks.h"
#include "support/Progress.h"

#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
struct RenderArgs
{
    std::string motion, audio, beats, title;
    std::vector<std::string> outs;
    double start = 0.0;
    bool smooth = false, beatFlash = true;
    int width = 1280, height = 720;
};

/** Checks every output's type before anything is read or written, so a typo costs nothing. */
void checkOutputs (const RenderArgs& args)
{
    for (const auto& out : args.outs)
    {
        const auto ext = lowerExtension (out);
        if (ext != ".mp4" && ext != ".html" && ext != ".glb" && ext != ".gltf" && ext != ".npy" && ext != ".json"
            && ext != ".csv")
            throw Error (out, "unknown output type", ".mp4, .html, .glb, .gltf, .npy, .json or .csv",
                         ext.empty() ? "no extension" : ext);
        if (ext == ".html" && args.audio.empty())
            throw Error (out, "a report page needs the music", "--audio", "none");
        if (fs::is_directory (out))
            throw Error (out, "is a folder: give a file name with one of .mp4, .html, .glb, .gltf, .npy, .json, .csv");
        checkOutputFolder (folderOf (out));
    }
    if (! args.audio.empty())
        refuseOverwritingInput (args.outs, args.audio, "audio");
}

/** Whether any output has this extension. */
bool writes (const RenderArgs& args, const std::string& ext)
{
    for (const auto& out : args.outs)
        if (lowerExtension (out) == ext)
            return true;
    return false;
}

/** The music under the motion: its mel from --start for the motion's length (empty without --audio, or when no
    output reads it: the page does, and a video's flashes when no --beats are given). */
Music listenUnder (const RenderArgs& args, const Motion& motion)
{
    const bool flashesTracked = writes (args, ".mp4") && args.beatFlash && args.beats.empty();
    if (args.audio.empty() || ! (writes (args, ".html") || flashesTracked))
        return {};
    Request request;
    request.start = args.start;
    request.duration = motion.seconds();
    auto music = Conductor::listen (args.audio, request);
    warnIfAudioEndsEarly (args.audio, args.start, request.duration, music.seconds);
    return music;
}

/** The beats to flash, in seconds from the motion's first frame: the given ones, else the beat tracker's of the music
    (found only for a video, the one output that flashes them). */
std::vector<double> flashedBeats (const RenderArgs& args, const std::vector<double>& given, const Music& music)
{
    if (! args.beatFlash || ! writes (args, ".mp4"))
        return {};
    if (! args.beats.empty())
        return given;
    return music.mel.frames > 0 ? musicBeats (music.mel).seconds : std::vector<double> {};
}

/** The beats the motion follows, in seconds from its first frame, read once: --beats, else the ones `generate
    --report` wrote beside the motion (NAME.beats.txt for NAME.npy, .json or .csv) when there, readable and not older
    than the motion (a file left by an earlier run is not its beats). Sets args.beats to the file used (or none). */
std::vector<double> readGivenBeats (RenderArgs& args)
{
    const auto shifted = [&] (const std::string& file) { return shiftedBeats (readBeatFile (file), -args.start, 0.0); };
    if (! args.beats.empty())
        return shifted (args.beats).seconds;
    const auto beside = fs::path (args.motion).replace_extension (".beats.txt");
    if (! fs::is_regular_file (beside))
        return {};
    if (fs::last_write_time (beside) < fs::last_write_time (args.motion))
    {
        std::printf ("beats: %s is older than the motion, so not its beats: not used (--beats to use it)\n",
                     beside.string().c_str());
        return {};
    }
    try
    {
        auto beats = shifted (beside.string()).seconds;
        std::printf ("beats: %s, the beats generate wrote beside the motion (--beats to give others)\n",
                     beside.string().c_str());
        args.beats = beside.string();
        return beats;
    }
    catch (const std::exception& e)
    {
        std::printf ("beats: %s not used: %s\n", beside.string().c_str(), e.what());
        return {};
    }
}

void writeVideo (const std::string& path, const Motion& motion, const std::vector<double>& beats,
                 const RenderArgs& args)
{
    VideoOptions options;
    options.width = args.width;
    options.height = args.height;
    options.title = args.title.empty() ? fs::path (args.motion).filename().string() : args.title;
    options.beatTimes = beats;
    Progress progress ("video", double (motion.frames), { "frames" });
    ExportControl control;
    control.progress = [&] (double f) { progress.update (f * motion.frames); };
    if (args.audio.empty())
        exportVideo (path, motion, {}, options, control);
    else
        exportVideoWithAudioFile (path, motion, args.audio, options, control, args.start);
    progress.finish();
    std::printf ("wrote %s (%d frames%s, %zu beats flashing)\n", path.c_str(), motion.frames,
                 args.audio.empty() ? ", no sound" : ", with the music", beats.size());
}

void writeOne (const std::string& path, const Motion& motion, const Music& music, const std::vector<double>& given,
               const std::vector<double>& beats, const RenderArgs& args)
{
    const auto ext = lowerExtension (path);
    if (! fs::path (path).parent_path().empty())
        fs::create_directories (fs::path (path).parent_path());
    if (ext == ".mp4")
        return writeVideo (path, motion, beats, args);
    if (ext == ".html")
    {
        const auto svg = (fs::path (path).parent_path() / fs::path (path).stem()).string() + ".beats.svg";
        const auto& followed = given;
        const auto bc = writeBeatReport (path, svg, fs::path (args.audio).filename().string(), music.mel, motion,
                                         followed, ReportMusic { args.audio, args.start, false });
        std::printf ("wrote %s and %s (beat consistency to the beat tracker's beats: music->motion %.3f, "
                     "motion->music %.3f",
                     path.c_str(), svg.c_str(), bc.tracker.musicToMotion.score, bc.tracker.motionToMusic.score);
        if (! followed.empty())
            std::printf ("; %.3f / %.3f to the %zu beats followed (%s)", bc.followed.musicToMotion.score,
                         bc.followed.motionToMusic.score, followed.size(), args.beats.c_str());
        std::printf (")\n");
        return;
    }
    if (ext == ".glb" || ext == ".gltf")
    {
        GltfOptions options;
        options.sourceAudio = args.audio.empty() ? std::string() : fs::path (args.audio).filename().string();
        options.startSeconds = args.start;
        options.beatSeconds = given;
        exportGltf (path, motion, options);
    }
    else
        exportMotion (path, motion);
    std::printf ("wrote %s\n", path.c_str());
}

void runRender (RenderArgs args)
{
    checkOutputs (args);
    auto motion = readMotionFile (args.motion);
    const auto given = readGivenBeats (args);
    if (args.smooth)
        motion = presentMotion (motion, Presentation {});
    std::printf ("%s: %d frames (%.1f s at 30 fps)%s\n", args.motion.c_str(), motion.frames, motion.seconds(),
                 args.smooth ? ", smoothed and limbs held as generate presents motion" : "");
    const auto music = listenUnder (args, motion);
    const auto beats = flashedBeats (args, given, music);
    for (const auto& out : args.outs)
        writeOne (out, motion, music, given, beats, args);
}
} // namespace

void addRenderCommand (CLI::App& app)
{
    auto* command = app.add_subcommand (
        "render", "Write existing motion (.npy, .json, .csv) as an MP4 video, glTF, a report page or another layout");
    auto args = std::make_shared<RenderArgs>();
    command
        ->add_option ("--motion", args->motion,
                      "The motion: generate's .npy or .json, a ConductorMotion100 clip's motion.npy, a .csv of "
                      "the exporters' layout; (frames, 13, 2) at 30 fps")
        ->required()
        ->check (CLI::ExistingFile);
    command
        ->add_option ("--out", args->outs,
                      "A file to write, its type by its extension: .mp4, .html (the report page, needs --audio), .glb, "
                      ".gltf, .npy, .json, .csv; give --out once for each")
        ->required();
    command
        ->add_option ("--audio", args->audio,
                      "The music under the motion (any file FFmpeg reads): the video's "
                      "sound, the beats that flash and the report page's music")
        ->check (CLI::ExistingFile);
    command
        ->add_option ("--start", args->start,
                      "Where in the audio the motion's first frame lies, in seconds "
                      "(generate's --start)")
        ->check (nonNegative());
    command
        ->add_option ("--beats", args->beats,
                      "The beats the motion follows (seconds from the audio's start, as generate's --beats and "
                      ".beats.txt): flashed in the video instead of the beat tracker's, and shown on the report "
                      "page; default: the NAME.beats.txt `generate --report` wrote beside the motion, when there "
                      "and not older (give render generate's --start too)")
        ->check (CLI::ExistingFile);
    command->add_flag ("!--no-beat-flash", args->beatFlash, "No flash on the beats in the video");
    command->add_flag ("--smooth", args->smooth,
                       "Present the motion as generate does (Savitzky-Golay smoothing, limbs held at their mean "
                       "lengths) before writing it; off by default: the motion as the file holds it");
    command->add_option ("--title", args->title, "The video's title (default: the motion file's name)");
    command->add_option ("--width", args->width, "Video width (even)")->check (evenBetween (16, 7680));
    command->add_option ("--height", args->height, "Video height (even)")->check (evenBetween (16, 4320));
    command->callback ([args] { runRender (*args); });
}

} // namespace ictus::cli
