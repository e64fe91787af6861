// The HTML reports as a browser shows them: each page is loaded in headless Chromium (Debian's `chromium`), plays
// for a second of its clock, and its screenshot must show the conductor drawn where the page says it is, with no
// script error logged. Skipped where chromium is not installed.
#include "CliTestSupport.h"
#include "ConductorPainter.h"
#include "TestSupport.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace ictus;

namespace
{
constexpr int windowWidth = 1100, windowHeight = 1500;

bool haveChromium()
{
    return std::system ("command -v chromium >/dev/null 2>&1") == 0;
}

/** What Chromium made of a page: its DOM after the run, its log (console messages included), a screenshot. */
struct PageRun
{
    std::string dom, log;
    std::map<std::string, std::string> status; ///< the page's status line, key=value
    PixelImage shot;
};

/** Runs headless Chromium on a page (fragment: "play", "clock", "sort=N" as the page reads them) for two seconds of
    virtual time, once for the DOM and once for a screenshot. */
PageRun loadPage (const std::string& page, const std::string& fragment, const std::string& dir)
{
    const auto url = "'file://" + fs::absolute (page).string() + "#" + fragment + "'";
    const auto flags = "chromium --headless --no-sandbox --disable-gpu --autoplay-policy=no-user-gesture-required "
                       "--force-device-scale-factor=1"
                       " --hide-scrollbars --mute-audio --user-data-dir="
                       + dir + "/profile --window-size=" + std::to_string (windowWidth) + ","
                       + std::to_string (windowHeight) + " --virtual-time-budget=2000 --enable-logging=stderr --v=0 ";
    PageRun run;
    fs::remove (dir + "/shot.png");
    std::system ((flags + "--dump-dom " + url + " >" + dir + "/dom.html 2>" + dir + "/dom.log").c_str());
    std::system ((flags + "--screenshot=" + dir + "/shot.png " + url + " >/dev/null 2>" + dir + "/shot.log").c_str());
    run.dom = test::fileText (dir + "/dom.html");
    run.log = test::fileText (dir + "/dom.log") + test::fileText (dir + "/shot.log");
    const auto at = run.dom.find ("id=\"ictus-status\"");
    if (at != std::string::npos)
    {
        const auto from = run.dom.find ('>', at) + 1;
        std::istringstream fields (run.dom.substr (from, run.dom.find ('<', from) - from));
        for (std::string field; fields >> field;)
            if (const auto eq = field.find ('='); eq != std::string::npos)
                run.status[field.substr (0, eq)] = field.substr (eq + 1);
    }
    if (fs::exists (dir + "/shot.png"))
        run.shot = readPng (dir + "/shot.png");
    return run;
}

/** The page's figure boxes ("x,y,w,h;..." in CSS pixels, the screenshot's at scale 1). */
std::vector<std::array<int, 4>> figureBoxes (const PageRun& run)
{
    std::vector<std::array<int, 4>> boxes;
    std::istringstream all (run.status.count ("figures") ? run.status.at ("figures") : "");
    for (std::string box; std::getline (all, box, ';');)
    {
        std::array<int, 4> b {};
        std::replace (box.begin(), box.end(), ',', ' ');
        std::istringstream (box) >> b[0] >> b[1] >> b[2] >> b[3];
        boxes.push_back (b);
    }
    return boxes;
}

/** Expects the run to have logged no script error and to have played a second, each figure box on screen to hold
    the conductor (the blue of its limbs, on a background that is mostly the page's white). */
void expectPlayedAndDrawn (const PageRun& run, std::size_t figures)
{
    ASSERT_FALSE (run.status.empty()) << "no status line in the page's DOM\n"
                                      << run.dom.substr (0, 400) << "\n"
                                      << run.log;
    EXPECT_EQ (run.status.at ("errors"), "0") << run.dom.substr (run.dom.find ("ictus-errors"), 400);
    EXPECT_EQ (run.dom.find ("<li>"), std::string::npos) << "the page listed an error";
    for (const char* marker : { "Uncaught", "SyntaxError", "TypeError", "ReferenceError" })
        EXPECT_EQ (run.log.find (marker), std::string::npos) << marker << " in Chromium's log:\n" << run.log;
    EXPECT_GE (std::stod (run.status.at ("t")), 1.0) << "played a second";
    EXPECT_GE (std::stoi (run.status.at ("frame")), 29) << "drew the frame a second in";
    const auto boxes = figureBoxes (run);
    ASSERT_EQ (boxes.size(), figures);
    ASSERT_EQ (run.shot.width, windowWidth);
    for (const auto& [x, y, w, h] : boxes)
    {
        ASSERT_TRUE (x >= 0 && y >= 0 && w > 50 && x + w <= run.shot.width && y + h <= run.shot.height)
            << x << "," << y << " " << w << "x" << h;
        int drawn = 0, blue = 0;
        for (int py = y + 2; py < y + h - 2; ++py)
            for (int px = x + 2; px < x + w - 2; ++px)
            {
                const auto p = run.shot.pixel (px, py);
                const int r = p >> 16 & 255, g = p >> 8 & 255, b = p & 255;
                drawn += r < 235 || g < 235 || b < 235;
                blue += b > 200 && r < 90 && g > 80 && g < 180;
            }
        const double area = double (w - 4) * (h - 4);
        EXPECT_GT (drawn, 0.002 * area) << "the figure at " << x << "," << y;
        EXPECT_LT (drawn, 0.5 * area) << "mostly background around the figure at " << x << "," << y;
        EXPECT_GT (blue, 100) << "the limbs' blue at " << x << "," << y;
    }
}

/** A six-second click track conducted by the bundled model with --report and the given options, in dir/g. */
std::string generateReport (const std::string& dir, const std::string& options = {})
{
    test::writeClickWav (dir + "/clicks.wav", 6.0, 120.0);
    const auto gen = test::runIctus ("generate --audio " + dir + "/clicks.wav --out " + dir
                                     + "/g --steps 2 --threads 1 --report" + options);
    EXPECT_EQ (gen.exitCode, 0) << gen.err;
    return dir + "/g/clicks.report.html";
}
} // namespace

TEST (ReportPage, GeneratePagePlaysTheConductorWithItsMusicBesideIt)
{
    if (! haveChromium())
        GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): the report pages are not checked in "
                        "a browser";
    const auto dir = test::tempDir ("report-page-link");
    const auto page = generateReport (dir);
    const auto html = test::fileText (page);
    EXPECT_NE (html.find ("src='../clicks.wav'"), std::string::npos) << "the music by its path relative to the page";
    EXPECT_EQ (html.find ("http"), std::string::npos) << "nothing fetched from the network";
    const auto run = loadPage (page, "play&clock", dir);
    expectPlayedAndDrawn (run, 1);
    EXPECT_EQ (run.status.at ("audio"), "playing") << "the <audio> found, decoded and played the file beside the page";
    EXPECT_LT (std::stod (run.status.at ("t")), 6.0);
}

TEST (ReportPage, GeneratePageWithEmbeddedAudioPlaysWithoutTheAudioFile)
{
    if (! haveChromium())
        GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): the report pages are not checked in "
                        "a browser";
    const auto dir = test::tempDir ("report-page-embed");
    const auto page = generateReport (dir, " --report-audio embed");
    EXPECT_NE (test::fileText (page).find ("src='data:audio/wav;base64,UklGR"), std::string::npos)
        << "the WAV file inside the page";
    fs::remove (dir + "/clicks.wav");
    const auto run = loadPage (page, "play&clock", dir);
    expectPlayedAndDrawn (run, 1);
    EXPECT_EQ (run.status.at ("audio"), "playing");
}

TEST (ReportPage, GeneratePageSaysWhenItsMusicCannotBePlayedAndPlaysByTheClock)
{
    if (! haveChromium())
        GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): the report pages are not checked in "
                        "a browser";
    const auto dir = test::tempDir ("report-page-missing");
    const auto page = generateReport (dir);
    fs::remove (dir + "/clicks.wav");
    const auto run = loadPage (page, "play", dir);
    expectPlayedAndDrawn (run, 1);
    EXPECT_EQ (run.status.at ("audio"), "error");
    EXPECT_EQ (run.status.at ("clock"), "clock");
    EXPECT_NE (run.dom.find ("cannot be played here"), std::string::npos) << "the page says why there is no music";
}

TEST (ReportPage, EvaluatePagePlaysEachSystemsConductorAndSortsItsTable)
{
    if (! haveChromium())
        GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs it): the report pages are not checked in "
                        "a browser";
    const auto dir = test::tempDir ("report-page-eval");
    test::writeTinyDataset (dir + "/data", 3, 1, 2, 6);
    const auto features =
        test::runIctus ("train-contrastive --data " + dir + "/data --out " + dir
                        + "/m2snet.ictus --steps 3 --batch 2 --window 6 --clip-seconds 2 --threads 1 --workers 1");
    ASSERT_EQ (features.exitCode, 0) << features.err;
    const auto eval =
        test::runIctus ("evaluate --data " + dir + "/data --model " + test::repoPath ("resources/models/default.ictus")
                        + " --features " + dir + "/m2snet.ictus --steps 2 --threads 1 --report " + dir
                        + "/report.html --log " + dir + "/m2snet.ictus.log.jsonl");
    ASSERT_EQ (eval.exitCode, 0) << eval.err;
    const auto html = test::fileText (dir + "/report.html");
    for (const char* shown : { "time (s)", "training step", "class='sortable'", "MSE (unit square&sup2;)" })
        EXPECT_NE (html.find (shown), std::string::npos) << shown;
    const auto run = loadPage (dir + "/report.html", "play&sort=1", dir);
    expectPlayedAndDrawn (run, 2); // ground truth and the model, side by side
    const auto body = run.dom.substr (run.dom.find ("<tbody>"), run.dom.find ("</tbody>") - run.dom.find ("<tbody>"));
    std::vector<double> mse;
    for (auto at = body.find ("<tr>"); at != std::string::npos; at = body.find ("<tr>", at + 1))
    {
        const auto cell = body.find ("data-v=\"", body.find ("</td>", at)) + 8;
        mse.push_back (body[cell] == '"' ? 1e300 : std::stod (body.substr (cell)));
    }
    ASSERT_EQ (mse.size(), 4u) << "ground truth, mean pose, random other clip, the model";
    EXPECT_TRUE (std::is_sorted (mse.begin(), mse.end())) << "sorted by MSE, rising";
    EXPECT_NE (run.dom.find ("class=\"up\""), std::string::npos) << "the sorted column's heading says so";
}
