// Issue 28 item 5: the plugin's Host tempo switch, `ictus generate --beats` and the beats the model finds are
// interchangeable ways of giving the bundled model the same beats. Run on the bundled model (skipped without it):
// 12.3 s of 120 BPM clicks, the host at 80 BPM 4/4 (beats every 0.75 s: exact in binary and in a beat file's
// milliseconds), 4 guided steps.
//
// The plugin conducts the capture in two calls by design: while audio comes, the newest half second is look-ahead only
// (ConductorSession::defaultLookaheadFrames), and the rest is made once the host stopped, from its streaming mel. So
// the host-tempo path is compared, bit for bit, with the same two Conductor calls on the same mel given the beat file;
// `ictus generate --beats` itself (one call on the whole file's mel) is printed beside it as a measured difference.

#include "EngineGenerator.h"
#include "HostTempoMap.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#if ICTUS_HAVE_ENGINE
 #include "ictus/Conductor.h"
 #include "audio/MelSpectrogram.h"
 #include "audio/StreamingMel.h"
 #include "data/BeatFile.h"

 #include <algorithm>
 #include <chrono>
 #include <cmath>
 #include <filesystem>
 #include <fstream>
 #include <thread>

using namespace ictus;

namespace
{
constexpr double audioSeconds = 12.3;

std::string bundledModel()
{
    return test::repoPath ("resources/models/default.ictus");
}

/** Mono 22.05 kHz clicks at 120 BPM: a decaying 1 kHz burst every half second from 0.1 s. */
std::vector<float> clicks()
{
    std::vector<float> y (std::size_t (audioSeconds * layout::sampleRate), 0.0f);
    for (std::size_t i = 0; i < y.size(); ++i)
    {
        const double t = double (i) / layout::sampleRate, since = std::fmod (t + 0.4, 0.5);
        y[i] = float (0.6 * std::exp (-since * 40.0) * std::sin (2.0 * 3.141592653589793 * 1000.0 * t));
    }
    return y;
}

/** The host's tempo map over the audio: 80 BPM in 4/4 from the timeline's start. */
HostTempoMap hostAt80()
{
    HostPosition p;
    p.sampleRate = 44100.0;
    p.hasPpq = p.hasBpm = p.hasTimeSignature = p.playing = true;
    p.bpm = 80.0;
    HostTempoMap map;
    map.add (0.0, audioSeconds, p);
    return map;
}

/** The captured audio as the worker hands it to a generator, with the host's beats when `map` is given. */
AudioSpan spanOf (const std::vector<float>& y, const HostTempoMap* map)
{
    AudioSpan span;
    span.end = std::int64_t (y.size());
    span.read = [&y] (std::int64_t start, std::int64_t count)
    {
        std::vector<float> out (std::size_t (count), 0.0f);
        for (std::int64_t i = 0; i < count && start + i < std::int64_t (y.size()); ++i)
            out[std::size_t (i)] = y[std::size_t (start + i)];
        return out;
    };
    if (map != nullptr)
        span.hostBeats = [map] (double from, double to) { return map->beats (from, to); };
    return span;
}

/** The plugin's path: the engine generator extends as the worker does (the frames the capture holds, in one
    chunk), once while the audio is fresh, then again after the host stopped; returns the motion. */
Motion pluginMotion (const std::vector<float>& y, const HostTempoMap* map, bool hostTempo,
                     BeatGrid* lastFollowed = nullptr)
{
    auto generator = defaultGeneratorFactory() (bundledModel());
    GenerationSettings settings;
    settings.steps = 4;
    settings.hostTempo = hostTempo;
    const auto span = spanOf (y, map);
    const int target = int (span.end / samplesPerMotionFrame);
    std::atomic<bool> cancel { false };
    auto motion = generator->extend (Motion(), span, target, settings, {}, cancel);
    EXPECT_LT (motion.frames, target) << "the newest half second is look-ahead while audio comes";
    std::this_thread::sleep_for (std::chrono::milliseconds (350)); // the host stopped
    motion = generator->extend (motion, span, target, settings, {}, cancel);
    EXPECT_EQ (motion.frames, target);
    if (lastFollowed != nullptr)
        *lastFollowed = generator->followedBeats();
    return motion;
}

/** The plugin's streaming mel of the audio, before and after the stream is finished. */
std::pair<MelFrames, MelFrames> streamedMel (const std::vector<float>& y)
{
    StreamingMel stream;
    MelFrames mel;
    stream.push (y.data(), y.size(), mel);
    auto fresh = mel;
    stream.finish (mel);
    return { fresh, mel };
}

/** The options the engine generator and `ictus generate` both use for these settings on this model. */
Request optionsFor (const Conductor& conductor, const BeatGrid& beats = {})
{
    Request o;
    o.steps = 4;
    o.guidance = conductor.guidanceFor (Request {});
    o.beats = beats;
    return o;
}

/** The same two calls through the Conductor: to the look-ahead before the fresh mel's end, then the rest. */
Motion twoCalls (Conductor& conductor, const std::vector<float>& y, const BeatGrid& beats)
{
    const auto [fresh, finished] = streamedMel (y);
    auto o = optionsFor (conductor, beats);
    const int target = int (y.size() / samplesPerMotionFrame);
    o.untilFrame =
        std::min (target, Conductor::motionFramesFor (fresh.frames) - ConductorSession::defaultLookaheadFrames);
    const auto first = conductor.extend (Motion(), fresh, o);
    o.untilFrame = std::min (target, Conductor::motionFramesFor (finished.frames));
    return conductor.extend (first, finished, o);
}

/** `ictus generate --beats FILE`'s reading of a beat file (useBeatFile with --start 0). */
BeatGrid throughBeatFile (const BeatGrid& grid, const std::string& name)
{
    const auto path = test::tempDir ("plugin-beat-paths") + "/" + name;
    {
        std::ofstream file (path);
        file << "# beats\n" << formatBeatList (grid);
    }
    return shiftedBeats (readBeatFile (path), -0.0, -1.0);
}

/** The largest and the mean absolute difference of two motions of one length. */
std::pair<double, double> difference (const Motion& a, const Motion& b)
{
    double largest = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < std::min (a.xy.size(), b.xy.size()); ++i)
        largest = std::max (largest, double (std::abs (a.xy[i] - b.xy[i]))), sum += std::abs (a.xy[i] - b.xy[i]);
    return { largest, sum / double (std::max<std::size_t> (1, a.xy.size())) };
}

 #define ICTUS_REQUIRE_BUNDLED_MODEL()            \
  if (! std::filesystem::exists (bundledModel())) \
   GTEST_SKIP() << "no bundled model at " << bundledModel();
} // namespace

TEST (BeatPaths, HostTempoGivesTheMotionABeatFileOfTheSameGridGives)
{
    ICTUS_REQUIRE_BUNDLED_MODEL();
    const auto y = clicks();
    const auto map = hostAt80();
    const auto grid = map.beats (0.0, audioSeconds);
    ASSERT_EQ (grid.seconds.size(), 17u); // 0, 0.75, ..., 12
    ASSERT_TRUE (grid.hasBars());
    auto conductor = Conductor::load (bundledModel());
    ASSERT_TRUE (conductor->info().followsBeats);
    const auto fromFile = throughBeatFile (grid, "host80.beats.txt");
    ASSERT_EQ (fromFile.seconds, grid.seconds) << "the beat file keeps these times exactly";
    BeatGrid followed;
    const auto host = pluginMotion (y, &map, true, &followed);
    const auto file = twoCalls (*conductor, y, fromFile);
    EXPECT_EQ (host.xy, file.xy) << "bit-identical: the same beats reach the same model calls";
    EXPECT_EQ (followed.seconds, grid.seconds) << "and the generator reports the host's beats as the ones followed";
    EXPECT_EQ (followed.indexInBar, grid.indexInBar);
    EXPECT_NE (host.xy, pluginMotion (y, &map, false).xy)
        << "the host's 80 BPM steers the motion away from the clicks' 120";

    // What `ictus generate --beats` itself makes (one call on the whole file's mel), against the plugin's motion.
    const auto oneShot = conductor->generate (streamedMel (y).second, optionsFor (*conductor, fromFile)).raw;
    const auto fileMel = conductor->generate (melSpectrogram (y), optionsFor (*conductor, fromFile)).raw;
    const auto [lookMax, lookMean] = difference (host, oneShot);
    const auto [melMax, melMean] = difference (oneShot, fileMel);
    std::printf ("[ measured ] plugin (two calls) vs one call, same streamed mel: max %.4f mean %.5f; streamed vs "
                 "whole-file mel, one call each: max %.4f mean %.5f (ConductorMotion100 units, shoulder width 0.2)\n",
                 lookMax, lookMean, melMax, melMean);
}

TEST (BeatPaths, GivingTheModelTheBeatsItFindsChangesNothing)
{
    ICTUS_REQUIRE_BUNDLED_MODEL();
    const auto y = clicks();
    const auto mel = melSpectrogram (y); // as `ictus generate` and `ictus beats` read a file
    auto conductor = Conductor::load (bundledModel());
    const auto none = optionsFor (*conductor);
    const auto found = conductor->followedBeats (mel, none);
    ASSERT_GE (found.seconds.size(), 8u);
    ASSERT_TRUE (found.hasBars());
    const auto withFound = conductor->generate (mel, none).raw;
    EXPECT_EQ (conductor->generate (mel, optionsFor (*conductor, found)).raw.xy, withFound.xy)
        << "bit-identical: given beats and bars are followed as they are, found ones are followed as found";
    EXPECT_EQ (conductor->generate (mel, optionsFor (*conductor, BeatGrid { found.seconds, {}, {} })).raw.xy,
               withFound.xy)
        << "given the beats alone, the model finds the same bars for them";

    // The beat file keeps milliseconds: the found beats written and read back are up to 0.5 ms off.
    const auto [fileMax, fileMean] = difference (
        conductor->generate (mel, optionsFor (*conductor, throughBeatFile (found, "found.beats.txt"))).raw, withFound);
    std::printf ("[ measured ] the found beats through a beat file (ms) vs found: max %.5f mean %.6f\n", fileMax,
                 fileMean);
}

TEST (BeatPaths, TheEngineGeneratorReportsTheBeatsItsModelFound)
{
    ICTUS_REQUIRE_BUNDLED_MODEL();
    const auto y = clicks();
    BeatGrid followed;
    pluginMotion (y, nullptr, false, &followed);
    auto conductor = Conductor::load (bundledModel());
    const auto expected = conductor->followedBeats (streamedMel (y).second, optionsFor (*conductor));
    ASSERT_GE (expected.seconds.size(), 8u);
    EXPECT_EQ (followed.seconds, expected.seconds)
        << "the beats of the finished mel, found once in the generating pass";
    EXPECT_EQ (followed.indexInBar, expected.indexInBar);
}

#endif
