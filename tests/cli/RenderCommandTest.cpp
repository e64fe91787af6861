// `ictus render`: motion generate wrote (or any other) rendered again, as a user re-renders a take.
#include "CliTestSupport.h"
#include "TestSupport.h"
#include "core/Npy.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <thread>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace ictus;
using test::expectCleanError;
using test::runIctus;

namespace
{
/** The number printed after `label` in a command's output (NaN when it is not there). */
double printedAfter (const std::string& out, const std::string& label)
{
    const auto at = out.find (label);
    return at == std::string::npos ? std::nan ("") : std::stod (out.substr (at + label.size()));
}
} // namespace

TEST (Cli, RendersGeneratedMotionAsVideoGltfPageAndRawLayoutsAsGenerateDid)
{
    const auto dir = test::tempDir ("cli-render");
    test::writeClickWav (dir + "/clicks.wav", 8.0, 120.0);
    const auto made = runIctus ("generate --audio " + dir + "/clicks.wav --out " + dir + "/g --report --threads 1");
    ASSERT_EQ (made.exitCode, 0) << made.err;
    const auto motion = dir + "/g/clicks.npy";
    const auto r =
        runIctus ("render --motion " + motion + " --audio " + dir + "/clicks.wav --out " + dir + "/r/c.mp4 --out " + dir
                  + "/r/c.glb --out " + dir + "/r/c.html --out " + dir + "/r/c.json");
    ASSERT_EQ (r.exitCode, 0) << r.err;
    for (auto file : { "c.mp4", "c.glb", "c.html", "c.beats.svg", "c.json" })
        EXPECT_GT (fs::file_size (dir + "/r/" + file), 1000u) << file;
    EXPECT_EQ (printedAfter (r.out, "music->motion "), printedAfter (made.out, "music->motion ")) << r.out;
    EXPECT_EQ (printedAfter (r.out, "motion->music "), printedAfter (made.out, "motion->music ")) << r.out;
    EXPECT_NE (r.out.find ("with the music"), std::string::npos) << r.out;
    EXPECT_NE (r.out.find ("beats: " + dir + "/g/clicks.beats.txt"), std::string::npos)
        << "the beats generate wrote beside the motion: " << r.out;
    const auto followedScore = [] (const std::string& out)
    { return printedAfter (out.substr (std::min (out.size(), out.find ("motion->music "))), "; "); };
    EXPECT_NEAR (followedScore (r.out), followedScore (made.out), 0.005)
        << "the followed beats' consistency (the beat file keeps milliseconds)";
    std::ifstream listed (dir + "/g/clicks.beats.txt");
    int followed = 0;
    for (std::string line; std::getline (listed, line);)
        followed += ! line.empty() && line[0] != '#';
    EXPECT_GT (followed, 8);
    EXPECT_EQ (printedAfter (r.out, "with the music, "), followed) << "the video flashes the beats followed";

    std::ifstream in (dir + "/r/c.json");
    const auto json = nlohmann::json::parse (in);
    const auto values = readNpy (motion).toFloats();
    ASSERT_EQ (json["motion"].size() * 26, values.size());
    EXPECT_EQ (json["motion"][7][10][1].get<float>(), values[7 * 26 + 10 * 2 + 1]) << "the motion as the file held it";

    const auto again = runIctus ("render --motion " + dir + "/r/c.json --out " + dir + "/r/back.npy");
    ASSERT_EQ (again.exitCode, 0) << again.err;
    EXPECT_EQ (readNpy (dir + "/r/back.npy").toFloats(), values);

    // The motion made again later without --report: the beats beside it are an earlier run's.
    fs::last_write_time (motion, fs::last_write_time (dir + "/g/clicks.beats.txt") + std::chrono::seconds (2));
    const auto stale = runIctus ("render --motion " + motion + " --out " + dir + "/r/s.glb");
    ASSERT_EQ (stale.exitCode, 0) << stale.err;
    EXPECT_NE (stale.out.find ("older than the motion"), std::string::npos) << stale.out;
}

TEST (Cli, RenderRefusesAnUnknownOutputOrAPageWithoutMusicBeforeWritingAnything)
{
    const auto dir = test::tempDir ("cli-render-bad");
    const std::vector<float> still (3 * 13 * 2, 0.5f);
    writeNpy (dir + "/m.npy", still.data(), { 3, 13, 2 });
    expectCleanError (
        runIctus ("render --motion " + dir + "/m.npy --out " + dir + "/o/a.glb --out " + dir + "/o/a.bvh"),
        "a.bvh: unknown output type");
    expectCleanError (runIctus ("render --motion " + dir + "/m.npy --out " + dir + "/o/a.html"),
                      "a report page needs the music");
    writeNpy (dir + "/flat.npy", still.data(), { 3, 26 });
    expectCleanError (runIctus ("render --motion " + dir + "/flat.npy --out " + dir + "/o/a.glb"),
                      "expected (frames, 13, 2), got (3, 26)");
    expectCleanError (
        runIctus ("render --motion " + dir + "/m.npy --out " + dir + "/o/a.glb --out " + dir + "/o/a.mp4 --width 1279"),
        "--width: must be even (H.264 video needs even sizes), got 1279");
    EXPECT_FALSE (fs::exists (dir + "/o"));

    // A video of the same name as its music (an .mp4 in, an .mp4 out) would replace the music.
    test::writeClickWav (dir + "/in.mp4", 1.0, 120.0);
    const auto before = fs::file_size (dir + "/in.mp4");
    expectCleanError (runIctus ("render --motion " + dir + "/m.npy --audio " + dir + "/in.mp4 --out " + dir
                                + "/o/a.glb --out " + dir + "/./in.mp4"),
                      "would overwrite the audio it is made from");
    EXPECT_EQ (fs::file_size (dir + "/in.mp4"), before);
    EXPECT_FALSE (fs::exists (dir + "/o"));
}

TEST (Cli, GenerateChecksWhereItWritesBeforeAnyWorkAndNeverReplacesItsMusic)
{
    const auto dir = test::tempDir ("cli-generate-outputs");
    test::writeClickWav (dir + "/song.mp4", 1.0, 120.0); // a video file is audio to generate, too
    const auto before = fs::file_size (dir + "/song.mp4");
    expectCleanError (runIctus ("generate --audio " + dir + "/song.mp4 --out " + dir + " --mp4"),
                      "song.mp4: would overwrite the audio it is made from");
    EXPECT_EQ (fs::file_size (dir + "/song.mp4"), before);
    EXPECT_FALSE (fs::exists (dir + "/song.npy")) << "nothing written";
    std::ofstream (dir + "/afile") << "a file, not a folder";
    expectCleanError (runIctus ("generate --audio " + dir + "/song.mp4 --out " + dir + "/afile"),
                      "afile: the output folder is a file");
    const auto unmakeable = runIctus ("generate --audio " + dir + "/song.mp4 --out /proc/ictus-none/o");
    expectCleanError (unmakeable, "the output folder"); // cannot be made (root), or /proc cannot be written in
    EXPECT_NE (unmakeable.err.find ("/proc"), std::string::npos) << unmakeable.err;
    expectCleanError (runIctus ("generate --audio " + dir + "/song.mp4 --out " + dir + "/o --mp4 --height 719"),
                      "--height: must be even");
    expectCleanError (runIctus ("generate --audio " + dir + "/song.mp4 --out " + dir + "/o --seed -1"),
                      "--seed: must be a whole number from 0 to 18446744073709551615, got -1");
    expectCleanError (
        runIctus ("generate --audio " + dir + "/song.mp4 --out " + dir + "/o --seed 18446744073709551616"),
        "got 18446744073709551616");
    EXPECT_FALSE (fs::exists (dir + "/o"));
}

TEST (Cli, ASignalDuringAWriteLeavesNoTemporaryFileKeepsTheFileItWouldReplaceAndEndsTheProcessAsTheSignalDoes)
{
    const auto dir = test::tempDir ("cli-interrupt");
    const std::vector<float> still (std::size_t (3600) * 13 * 2, 0.5f); // two minutes: seconds of encoding
    writeNpy (dir + "/m.npy", still.data(), { 3600, 13, 2 });
    std::ofstream (dir + "/take.mp4") << "the earlier take";
    const auto motion = dir + "/m.npy", out = dir + "/take.mp4", err = dir + "/err";
    const pid_t child = ::fork();
    ASSERT_GE (child, 0);
    if (child == 0)
    {
        const int fd = ::open (err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2 (fd, 2);
        ::execl (ICTUS_EXECUTABLE, "ictus", "render", "--motion", motion.c_str(), "--out", out.c_str(), nullptr);
        ::_exit (127);
    }
    const auto writing = [&]
    {
        for (const auto& entry : fs::directory_iterator (dir))
            if (entry.path().filename().string().find ("tmp-") != std::string::npos)
                return true;
        return false;
    };
    for (int i = 0; i < 1200 && ! writing(); ++i)
        std::this_thread::sleep_for (std::chrono::milliseconds (50));
    ::kill (child, SIGTERM);
    int status = 0;
    ASSERT_EQ (::waitpid (child, &status, 0), child);
    const auto slurp = [] (const std::string& path)
    {
        std::ifstream in (path);
        return std::string ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char>());
    };
    EXPECT_TRUE (WIFSIGNALED (status) && WTERMSIG (status) == SIGTERM)
        << "killed by the signal, as a shell loop or a parent expects, not exit " << WEXITSTATUS (status);
    EXPECT_NE (slurp (err).find ("interrupted"), std::string::npos) << slurp (err);
    EXPECT_EQ (slurp (out), "the earlier take");
    EXPECT_FALSE (writing()) << "no temporary file left";
}
