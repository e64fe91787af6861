// `ictus render`: motion generate wrote (or any other) rendered again, as a user re-renders a take.
#include "CliTestSupport.h"
#include "TestSupport.h"
#include "core/Npy.h"

#include <nlohmann/json.hpp>

#include <chrono>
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
    EXPECT_FALSE (fs::exists (dir + "/o"));
}
