#include "api/ConductorImpl.h"
#include "ictus/Error.h"
#include "core/Threads.h"
#include "diffusion/DiffusionCheckpoint.h"
#include "TestSupport.h"
#include "TinyModel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

using namespace ictus;

namespace
{
DiffusionModel tinyModel (bool guidanceTrained, bool normalized = false)
{
    DiffusionModelConfig c;
    if (normalized)
        for (int k = 0; k < 26; ++k)
            c.motionMean.push_back (0.3f + 0.01f * float (k)), c.motionScale = 0.05;
    c.guidanceTrained = guidanceTrained;
    return test::tinyDiffusionModel (c, 4);
}

std::unique_ptr<Conductor> tinyConductor (bool guidanceTrained = true)
{
    return makeConductor (tinyModel (guidanceTrained), "test:tiny", "0");
}

MelFrames mel (int frames)
{
    return test::sineMel (frames);
}

Request fast()
{
    Request o;
    o.steps = 3;
    o.guidance = 1.0f; // conditional sampling, as these tests were written for
    return o;
}

using test::expectErrorMentioning;

std::string sha256sumOf (const std::string& path)
{
    std::string out;
    if (auto* p = popen (("sha256sum '" + path + "'").c_str(), "r"))
    {
        char buf[128] = {};
        if (fgets (buf, sizeof buf, p))
            out = std::string (buf).substr (0, 64);
        pclose (p);
    }
    return out;
}
} // namespace

TEST (Conductor, GeneratesOneMotionFramePerThreeMelFrames)
{
    auto c = tinyConductor();
    EXPECT_EQ (Conductor::motionFramesFor (900), 300);
    EXPECT_EQ (Conductor::motionFramesFor (901), 301);
    auto m = c->generate (mel (400), fast()).raw;
    EXPECT_EQ (m.frames, 134);
    EXPECT_EQ (m.xy.size(), size_t (134 * 26));
    EXPECT_EQ (c->info().maxWindowFrames, 60);
    EXPECT_TRUE (c->followedBeats (mel (400), fast()).seconds.empty())
        << "a model without the beat phase follows no beats";
}

TEST (Conductor, SameSeedSameMotionAndExtendKeepsThePast)
{
    auto c = tinyConductor();
    auto o = fast();
    o.guidance = 2.0f;
    auto a = c->generate (mel (300), o).raw;
    EXPECT_EQ (a.xy, c->generate (mel (300), o).raw.xy);
    auto more = c->extend (a, mel (600), o);
    ASSERT_EQ (more.frames, 200);
    EXPECT_TRUE (std::equal (a.xy.begin(), a.xy.end(), more.xy.begin()));
}

TEST (Conductor, Float32OptionTurnsTheFastArithmeticOffAndTheFastStaysClose)
{
    auto c = tinyConductor();
    auto o = fast();
    o.guidance = 2.0f;
    o.bfloat16 = false;
    const auto exact = c->generate (mel (300), o).raw;
    o.bfloat16 = true;
    const auto fast16 = c->generate (mel (300), o).raw;
    o.bfloat16 = false;
    EXPECT_EQ (c->generate (mel (300), o).raw.xy, exact.xy) << "float32 again after bfloat16";
    float scale = 0.0f, diff = 0.0f;
    for (std::size_t i = 0; i < exact.xy.size(); ++i)
        scale = std::max (scale, std::abs (exact.xy[i])), diff = std::max (diff, std::abs (exact.xy[i] - fast16.xy[i]));
    ASSERT_GT (scale, 0.1f);
    if (nativeBfloat16())
    {
        EXPECT_GT (diff, 0.0f) << "the bfloat16 products were not used";
        EXPECT_LT (diff, 2e-2f * scale);
    }
    else // float32 throughout; only the music encoder's layout differs
        EXPECT_LT (diff, 1e-4f * scale) << "no native bfloat16 here: float32 throughout";
}

TEST (Conductor, NormalizedModelsGenerateInDataCoordinatesAndKeepThePastExactly)
{
    auto plain = makeConductor (tinyModel (false), "test:plain", "0");
    auto normalized = makeConductor (tinyModel (false, true), "test:normalized", "0");
    auto o = fast();
    o.holdFraming = false; // held, each window is scaled about the body in the picture, which the two models draw apart
    const auto a = plain->generate (mel (300), o).raw, b = normalized->generate (mel (300), o).raw;
    ASSERT_EQ (a.frames, b.frames);
    for (std::size_t i = 0; i < a.xy.size(); i += 97) // the same network output, mapped by x * 0.05 + mean
        EXPECT_NEAR (b.xy[i], a.xy[i] * 0.05f + (0.3f + 0.01f * float (i % 26)), 1e-5f) << i;
    const auto more = normalized->extend (b, mel (600), fast());
    EXPECT_TRUE (std::equal (b.xy.begin(), b.xy.end(), more.xy.begin()));
}

TEST (Conductor, BadInputsGiveClearErrors)
{
    auto c = tinyConductor (false);
    expectErrorMentioning ([&] { c->generate (MelFrames(), fast()).raw; }, "empty");
    auto nan = mel (30);
    nan.values[130] = std::nanf ("");
    expectErrorMentioning ([&] { c->generate (nan, fast()).raw; }, "NaN");
    auto shortValues = mel (30);
    shortValues.values.pop_back();
    expectErrorMentioning ([&] { c->generate (shortValues, fast()).raw; }, "values");
    auto o = fast();
    o.guidance = 3.0f;
    expectErrorMentioning ([&] { c->generate (mel (30), o).raw; }, "guidance");
    o = fast();
    o.steps = 0;
    expectErrorMentioning ([&] { c->generate (mel (30), o).raw; }, "steps");
    o = fast();
    o.windowFrames = 61;
    expectErrorMentioning ([&] { c->generate (mel (300), o).raw; }, "window");
    Motion wrong;
    wrong.frames = 5;
    wrong.xy.resize (26 * 4);
    expectErrorMentioning ([&] { c->extend (wrong, mel (300), fast()); }, "motion");
    Motion tooLong;
    tooLong.frames = 20;
    tooLong.xy.resize (26 * 20);
    expectErrorMentioning ([&] { c->extend (tooLong, mel (30), fast()); }, "motion so far");
}

TEST (Conductor, CancelFromAnotherThreadReturnsFinishedWindows)
{
    auto c = tinyConductor();
    std::atomic<bool> cancel { false };
    std::vector<double> progress;
    Motion m;
    std::thread worker (
        [&]
        {
            m = c->generate (
                     mel (90 * 20), fast(),
                     [&] (double p)
                     {
                         progress.push_back (p);
                         if (p > 0.3)
                             cancel = true;
                     },
                     &cancel)
                    .raw;
        });
    worker.join();
    EXPECT_GT (m.frames, 0);
    EXPECT_LT (m.frames, 600);
    EXPECT_TRUE (std::is_sorted (progress.begin(), progress.end()));
    auto rest = c->extend (m, mel (90 * 20), fast());
    EXPECT_EQ (rest.frames, 600);
}

TEST (Conductor, LoadsTheAuthorsCheckpointWithItsHash)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto path = test::referencePath ("golden/dc_denoiser_2layer_T300.tar");
    auto c = Conductor::load (path);
    EXPECT_EQ (c->info().maxWindowFrames, 300);
    EXPECT_FALSE (c->info().supportsGuidance);
    EXPECT_EQ (c->modelHash(), sha256sumOf (path));
    EXPECT_NE (c->modelId().find ("dc_denoiser_2layer_T300"), std::string::npos);
    auto m = c->generate (mel (450), fast()).raw;
    EXPECT_EQ (m.frames, 150);
}

TEST (Conductor, RefusesFilesThatAreNotModels)
{
    expectErrorMentioning ([] { Conductor::load ("/nonexistent/model.ckpt"); }, "/nonexistent/model.ckpt");
    const auto dir = test::tempDir ("conductor");
    const auto path = dir + "/junk.ckpt";
    std::FILE* f = std::fopen (path.c_str(), "wb");
    std::fputs ("not a model", f);
    std::fclose (f);
    expectErrorMentioning ([&] { Conductor::load (path); }, "junk.ckpt");
}

TEST (Conductor, SavedCheckpointLoadsAndGeneratesTheSameMotion)
{
    auto model = tinyModel (true);
    const auto path = test::tempDir ("conductor-ckpt") + "/tiny.ictus";
    auto checkpoint = makeDiffusionCheckpoint (model, { { "name", "tiny-test-model" } });
    saveCheckpoint (path, checkpoint);
    auto loaded = Conductor::load (path);
    EXPECT_EQ (loaded->modelId(), "tiny-test-model");
    EXPECT_EQ (loaded->modelHash(), sha256sumOf (path));
    EXPECT_TRUE (loaded->info().supportsGuidance);
    auto o = fast();
    o.guidance = 1.5f;
    EXPECT_EQ (loaded->generate (mel (200), o).raw.xy, makeConductor (model, "x", "0")->generate (mel (200), o).raw.xy);
}

TEST (Conductor, ConvertedAuthorsCheckpointEqualsTheImportedOne)
{
    ICTUS_REQUIRE_REFERENCE();
    const auto tar = test::referencePath ("golden/dc_denoiser_2layer_T300.tar");
    const auto path = test::tempDir ("conductor-convert") + "/dc.ictus";
    convertReferenceDiffusion (tar, path);
    auto a = Conductor::load (tar)->generate (mel (300), fast()).raw;
    auto b = Conductor::load (path)->generate (mel (300), fast()).raw;
    EXPECT_EQ (a.xy, b.xy);
    EXPECT_THROW (diffusionModelFrom (loadCheckpoint (path, "m2snet")), Error);
}

TEST (Conductor, FaithfulPositionsAllowWindowsUpToThePositionTable)
{
    auto c = tinyConductor();
    auto o = fast();
    o.faithfulPositions = true;
    o.windowFrames = 90; // the table; trained window 60
    EXPECT_EQ (c->generate (mel (270), o).raw.frames, 90);
    o.windowFrames = 91;
    expectErrorMentioning ([&] { c->generate (mel (300), o).raw; }, "position table");
}

TEST (Conductor, TheShippedModelsTakeTheirOwnStepsAndFollowTheBeat)
{
    struct Shipped
    {
        const char* file;
        int steps;   ///< its own (distilled) or generate's default
        bool guided; ///< trained for guidance: two calls a step at guidance 2
    };
    for (const auto& m :
         { Shipped { "default", 16, false }, Shipped { "fast", 8, false }, Shipped { "full", 50, true } })
    {
        auto conductor = Conductor::load (test::repoPath ("resources/models/" + std::string (m.file) + ".ictus"));
        const auto info = conductor->info();
        EXPECT_EQ (info.ownSteps, m.guided ? 0 : m.steps) << m.file;
        EXPECT_EQ (info.supportsGuidance, m.guided) << m.file << ": a student's guidance is in its weights";
        EXPECT_TRUE (info.followsBeats) << m.file;
        Request request;
        request.duration = 8.0;
        request.steps = m.guided ? std::optional<int> (8) : std::nullopt; // the teacher at fewer steps: a quick check
        const auto result = conductor->generate (test::repoPath ("resources/example/example.ogg"), request);
        EXPECT_EQ (result.steps, m.guided ? 8 : m.steps) << m.file;
        EXPECT_EQ (result.guidance, 2.0f) << m.file << ": conducted at 2 (a student's, in its weights)";
        EXPECT_EQ (result.motion.frames, 240) << m.file;
        EXPECT_GE (result.beats.seconds.size(), 8u) << m.file << ": the example's beats over 8 s";
    }
    auto fast = Conductor::load (test::repoPath ("resources/models/fast.ictus"));
    Request more;
    more.duration = 8.0;
    more.steps = 20; // more steps when asked, on a respaced schedule
    EXPECT_EQ (fast->generate (test::repoPath ("resources/example/example.ogg"), more).steps, 20);
}

TEST (Conductor, AForkWaitsForTheModelCallUnderWayWhichStepsAsideAndTheNextCallRuns)
{
    // OpenBLAS stops its thread pool before a fork; a product under way in another thread would wait forever.
    auto c = tinyConductor();
    std::atomic<bool> inside { false }, neverCancelled { false };
    Motion made;
    auto slow = fast();
    slow.steps = 200;
    std::thread worker (
        [&]
        {
            made = c->extend (
                Motion(), mel (90 * 60), slow, [&] (double) { inside = true; }, &neverCancelled);
        });
    while (! inside)
        std::this_thread::yield();
    const pid_t child = ::fork();
    if (child == 0)
        ::_exit (0);
    ASSERT_GT (child, 0);
    int status = 0;
    ::waitpid (child, &status, 0);
    worker.join();
    EXPECT_LT (made.frames, 1800) << "the call under way stepped aside for the fork (its own cancel never set)";
    EXPECT_EQ (c->extend (Motion(), mel (90 * 20), fast(), {}, &neverCancelled).frames, 600) << "the next call runs";
}

TEST (Conductor, CallsOnTwoInstancesInOneProcessTakeTurnsAndAWaitingOneCanBeCancelled)
{
    // Two plugin instances' workers at once could hang OpenBLAS's pthreads server: each call runs alone.
    auto a = tinyConductor(), b = tinyConductor();
    std::atomic<bool> aInside { false }, bCalling { false }, bProgressed { false }, release { false };
    std::atomic<bool> overlapped { false }, cancelB { false };
    Motion fromB;
    std::thread first (
        [&]
        {
            a->generate (mel (90 * 20), fast(),
                         [&] (double)
                         {
                             if (! aInside.exchange (true)) // hold the call until b has asked (or 5 s)
                                 for (int i = 0; i < 500 && ! release; ++i)
                                     std::this_thread::sleep_for (std::chrono::milliseconds (10));
                             overlapped = overlapped || bProgressed;
                         });
        });
    while (! aInside)
        std::this_thread::yield();
    std::thread second (
        [&]
        {
            bCalling = true;
            fromB = b->extend (
                Motion(), mel (90 * 20), fast(), [&] (double) { bProgressed = true; }, &cancelB);
        });
    while (! bCalling)
        std::this_thread::yield();
    std::this_thread::sleep_for (std::chrono::milliseconds (200)); // b would be sampling by now without the lock
    EXPECT_FALSE (bProgressed) << "b's model work began while a's ran";
    cancelB = true; // b gives up waiting
    second.join();
    EXPECT_EQ (fromB.frames, 0) << "cancelled while waiting: nothing new";
    release = true;
    first.join();
    EXPECT_FALSE (overlapped);
    EXPECT_EQ (b->extend (Motion(), mel (90 * 20), fast()).frames, 600) << "the lock is free again";
}
