// bench_lookahead: what the plugin's look-ahead buys. Each recording is played into a ConductorSession as the plugin's
// worker feeds it (audio arriving STEP seconds at a time, an extension after each), once per look-ahead, and once
// conducted whole (Conductor::generate, one shot); the motion as shown is scored by Beat Consistency against the
// clip's true beats (a synthetic clip's truth.json beside the audio) or else the beat tracker's, over the frames every
// run made. Prints one row per recording and the means, each look-ahead paired against the first one given.
// Usage: bench_lookahead [model=PATH] [lookahead=30,15] [step=0.25] [duration=20] [seed=1|each] [given=1]
//        [refine=SECONDS] [reconduct=1|0] [out=DIR] AUDIO...
// given=1: the streamed runs follow the beats and bars the one-shot run found over the whole clip (what finding them
// as the audio arrives costs); given=2: its beats only. Each cell also gives the F-measure (+-70 ms) of the beats the
// run's frames followed against the reference beats and the mean offset of the matched ones (+: later). out=DIR
// writes each run's motion as shown (NAME.lookaheadL.npy, NAME.one-shot.npy) for plots (wrist-paths.py). seed=each:
// the i-th recording at seed i (each window's noise comes from the seed and its start only, so at one seed every
// recording is drawn from the same noise and their means do not average it out). refine=S: after the first
// look-ahead's stream, its session conducts the whole recording again in extensions of S seconds, as the plugin's
// worker refines a streamed take once the host has stopped (a column "refined"); reconduct=0: its extensions not said
// to re-conduct heard audio (SessionAudio::reconducting), so the session makes its mel again for each, as before
// session 33.
// Not part of Ictus: a measurement for ConductorSession::defaultLookaheadFrames.
#include "audio/MelSpectrogram.h"
#include "beats/Beats.h"
#include "data/Dataset.h"
#include "exporters/RawExporter.h"
#include "ictus/ConductorSession.h"
#include "ictus/Error.h"
#include "ictus/Presentation.h"
#include "metrics/BeatConsistency.h"
#include "metrics/MotionBeats.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace ictus;
namespace fs = std::filesystem;

namespace
{
struct Options
{
    std::string model; ///< empty: the bundled default
    std::vector<int> lookaheads { 30, 15 };
    double step = 0.25, duration = 20.0; ///< the worker extends about every 0.15-0.25 s on 2 cores
    std::uint64_t seed = 1;
    bool seedEach = false;   ///< seed=each: the i-th recording (from 1) conducted at seed i
    bool givenBeats = false; ///< the streamed runs follow the beats the one-shot run found (over the whole clip)
    bool givenBars = false;  ///< and its bars (given=1; given=2: the beats only, bars found as the audio arrives)
    double refine = 0.0;     ///< refine=S: the first stream conducted again in S-second extensions (0: not)
    bool reconduct = true;   ///< the refining extensions say they re-conduct heard audio (the plugin's worker does)
    std::string out;         ///< where to write the motions as shown (none: not written)
    std::vector<std::string> audio;
};

Options parse (int argc, char** argv)
{
    Options o;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        const auto eq = a.find ('=');
        const auto key = eq == std::string::npos ? std::string() : a.substr (0, eq), value = a.substr (eq + 1);
        if (key == "model")
            o.model = value;
        else if (key == "step")
            o.step = std::stod (value);
        else if (key == "duration")
            o.duration = std::stod (value);
        else if (key == "seed" && value == "each")
            o.seedEach = true;
        else if (key == "seed")
            o.seed = std::stoull (value);
        else if (key == "out")
            o.out = value;
        else if (key == "refine")
            o.refine = std::stod (value);
        else if (key == "reconduct")
            o.reconduct = value != "0";
        else if (key == "given")
            o.givenBeats = value == "1" || value == "2", o.givenBars = value == "1";
        else if (key == "lookahead")
        {
            o.lookaheads.clear();
            std::stringstream list (value);
            for (std::string item; std::getline (list, item, ',');)
                o.lookaheads.push_back (std::stoi (item));
        }
        else
            o.audio.push_back (a);
    }
    check (! o.audio.empty() && ! o.lookaheads.empty() && o.step > 0.0,
           "usage: bench_lookahead [model=PATH] [lookahead=30,15] [step=0.25] [duration=20] [seed=1|each] [given=1] "
           "[refine=SECONDS] [reconduct=1|0] [out=DIR] AUDIO...");
    return o;
}

/** One run's motion (raw) and the seconds its extensions took. */
struct Run
{
    Motion raw;
    std::vector<double> beats; ///< the beats each frame followed when it was made
    double seconds = 0.0;
    int calls = 0;
};

/** The whole audio so far conducted again on the session in extensions of `seconds`, from the first frame, as the
    plugin's worker refines a streamed take when the host has stopped (an extension that waits for the session to
    see the stream end is tried again after 0.35 s). */
Run refined (ConductorSession& session, SessionAudio audio, double seconds, bool reconduct, const Request& r,
             bool hostBeats)
{
    audio.reconducting = reconduct;
    Run run;
    const int total = int (audio.end / samplesPerMotionFrame), chunk = int (std::lround (seconds * layout::motionFps));
    for (int waits = 0; run.raw.frames < total && waits < 10;)
    {
        const auto t0 = std::chrono::steady_clock::now();
        const double before = double (run.raw.frames) / layout::motionFps;
        auto next = session.extend (run.raw, audio, std::min (total, run.raw.frames + chunk), r, hostBeats);
        run.seconds += std::chrono::duration<double> (std::chrono::steady_clock::now() - t0).count();
        ++run.calls;
        if (next.frames == run.raw.frames)
        {
            ++waits;
            std::this_thread::sleep_for (std::chrono::milliseconds (350));
            continue;
        }
        const double after = double (next.frames) / layout::motionFps;
        for (double b : session.followedBeats().seconds)
            if (b >= before && b < after)
                run.beats.push_back (b);
        run.raw = std::move (next);
    }
    return run;
}

/** The recording fed to a session `step` seconds at a time, an extension after each, as the plugin's worker does;
    with `refinedRun`, the session then refines the take (o.refine seconds an extension) into it. */
Run streamed (Conductor& conductor, const std::vector<float>& y, int lookahead, const Options& o, const Request& r,
              const BeatGrid& given, Run* refinedRun = nullptr)
{
    ConductorSession session (conductor, lookahead);
    SessionAudio audio;
    audio.hostBeats = [&given, &o] (double, double to)
    {
        BeatGrid g;
        for (std::size_t i = 0; i < given.seconds.size() && given.seconds[i] < to; ++i)
        {
            g.seconds.push_back (given.seconds[i]);
            if (given.hasBars() && o.givenBars)
                g.indexInBar.push_back (given.indexInBar[i]), g.beatsPerBar.push_back (given.beatsPerBar[i]);
        }
        return g;
    };
    audio.read = [&y] (std::int64_t start, std::int64_t count)
    {
        const auto from = std::min<std::int64_t> (start, std::int64_t (y.size()));
        const auto to = std::min<std::int64_t> (start + count, std::int64_t (y.size()));
        std::vector<float> out (y.begin() + from, y.begin() + to);
        out.resize (std::size_t (count), 0.0f);
        return out;
    };
    Run run;
    const auto stepSamples = std::int64_t (std::lround (o.step * layout::sampleRate));
    for (std::int64_t end = stepSamples; end <= std::int64_t (y.size()); end += stepSamples)
    {
        audio.end = end;
        const auto t0 = std::chrono::steady_clock::now();
        const double before = double (run.raw.frames) / layout::motionFps;
        run.raw = session.extend (run.raw, audio, int (end / samplesPerMotionFrame), r, ! given.seconds.empty());
        const double after = double (run.raw.frames) / layout::motionFps;
        for (double b : session.followedBeats().seconds)
            if (b >= before && b < after)
                run.beats.push_back (b);
        run.seconds += std::chrono::duration<double> (std::chrono::steady_clock::now() - t0).count();
        ++run.calls;
    }
    if (refinedRun != nullptr)
        *refinedRun = refined (session, audio, o.refine, o.reconduct, r, ! given.seconds.empty());
    return run;
}

/** The first `frames` of a motion as shown. */
Motion shownFrames (const Motion& raw, int frames)
{
    const auto shown = presentMotion (raw, Presentation {});
    return { frames, { shown.xy.begin(), shown.xy.begin() + std::ptrdiff_t (frames) * layout::joints * 2 } };
}

/** Beat Consistency (both directions) of the first `frames` of a motion as shown, against beats before its end. */
BeatConsistencyBoth scored (const Motion& raw, int frames, const std::vector<double>& beats)
{
    const auto cut = shownFrames (raw, frames);
    const double end = double (frames) / layout::motionFps;
    std::vector<double> music;
    for (double b : beats)
        if (b < end)
            music.push_back (b);
    return beatConsistencyCorrected (music, motionBeats (cut).seconds);
}

/** How beats match reference beats within +-70 ms over [0, end): the F-measure and the mean offset of the matches. */
struct BeatMatch
{
    double f = 0.0, offset = 0.0; ///< offset: seconds, positive when the beats come after the reference's
};

BeatMatch matchBeats (const std::vector<double>& found, const std::vector<double>& truth, double end)
{
    std::vector<double> f, t;
    for (double b : found)
        if (b < end)
            f.push_back (b);
    for (double b : truth)
        if (b < end)
            t.push_back (b);
    std::vector<bool> used (t.size(), false);
    int hits = 0;
    double offsets = 0.0;
    for (double b : f)
        for (std::size_t i = 0; i < t.size(); ++i)
            if (! used[i] && std::abs (t[i] - b) <= 0.07)
            {
                used[i] = true, ++hits, offsets += b - t[i];
                break;
            }
    if (f.empty() || t.empty())
        return {};
    return { 2.0 * hits / double (f.size() + t.size()), hits > 0 ? offsets / hits : 0.0 };
}

struct Column
{
    std::string name;
    std::vector<double> m2m, m2mu; ///< per recording: music->motion, motion->music
    double seconds = 0.0;
    int calls = 0;
};

double mean (const std::vector<double>& v)
{
    double s = 0.0;
    for (double x : v)
        s += x;
    return v.empty() ? 0.0 : s / double (v.size());
}

/** Mean and standard error of a - b, paired. */
std::pair<double, double> paired (const std::vector<double>& a, const std::vector<double>& b)
{
    std::vector<double> d;
    for (std::size_t i = 0; i < a.size(); ++i)
        d.push_back (a[i] - b[i]);
    const double m = mean (d);
    double ss = 0.0;
    for (double x : d)
        ss += (x - m) * (x - m);
    return { m, d.size() > 1 ? std::sqrt (ss / double (d.size() - 1) / double (d.size())) : 0.0 };
}

/** A column's name as a file name part: "lookahead 15" -> "lookahead15", "one shot" -> "one-shot". */
std::string columnFile (const std::string& name)
{
    auto file = name;
    if (file.rfind ("lookahead ", 0) == 0)
        file.erase (9, 1);
    std::replace (file.begin(), file.end(), ' ', '-');
    return file;
}

void printSummary (const std::vector<Column>& columns)
{
    std::printf ("\n%-14s %9s %9s %22s %22s %12s %9s\n", "run", "m->motion", "motion->m", "paired m->motion",
                 "paired motion->m", "s per call", "s in all");
    for (const auto& c : columns)
    {
        const auto a = paired (c.m2m, columns.front().m2m), b = paired (c.m2mu, columns.front().m2mu);
        std::printf ("%-14s %9.3f %9.3f %+12.3f +- %.3f %+12.3f +- %.3f %12.3f %9.1f\n", c.name.c_str(), mean (c.m2m),
                     mean (c.m2mu), a.first, a.second, b.first, b.second,
                     c.calls > 0 ? c.seconds / double (c.calls) : 0.0, c.seconds);
    }
}
} // namespace

int main (int argc, char** argv)
{
    try
    {
        const auto o = parse (argc, argv);
        if (! o.out.empty())
            fs::create_directories (o.out);
        auto conductor = Conductor::load (o.model);
        Request r;
        r.seed = o.seed;
        std::vector<Column> columns;
        for (int l : o.lookaheads)
            columns.push_back ({ "lookahead " + std::to_string (l), {}, {}, 0.0, 0 });
        if (o.refine > 0.0)
            columns.push_back ({ "refined", {}, {}, 0.0, 0 });
        columns.push_back ({ "one shot", {}, {}, 0.0, 0 });
        std::printf ("%-28s %6s  music->motion / motion->music per run (%s, then one shot)\n", "recording", "beats",
                     "look-ahead frames as given");
        for (std::size_t index = 0; index < o.audio.size(); ++index)
        {
            const auto& path = o.audio[index];
            r.seed = o.seedEach ? index + 1 : o.seed;
            const auto y = loadExcerptForMel (path, 0.0, o.duration);
            const auto mel = melSpectrogram (y);
            const auto folder = fs::path (path).parent_path().string();
            auto beats = readTruthBeats (folder);
            const bool truth = ! beats.empty();
            if (! truth)
                beats = musicBeats (mel).seconds;
            const Music music { mel, 0.0, double (y.size()) / layout::sampleRate };
            const auto once = conductor->generate (music, r);
            std::vector<Run> runs;
            Run refinedRun;
            for (int l : o.lookaheads)
                runs.push_back (streamed (*conductor, y, l, o, r, o.givenBeats ? once.beats : BeatGrid {},
                                          o.refine > 0.0 && runs.empty() ? &refinedRun : nullptr));
            if (o.refine > 0.0)
                runs.push_back (std::move (refinedRun));
            runs.push_back ({ once.raw, once.beats.seconds, 0.0, 0 });
            int frames = runs.front().raw.frames;
            for (const auto& run : runs)
                frames = std::min (frames, run.raw.frames);
            const auto clip = fs::path (folder);
            const auto name =
                truth ? (clip.parent_path().filename() / clip.filename()).string() : fs::path (path).stem().string();
            std::printf ("%-28s %6s ", name.c_str(), truth ? "truth" : "track");
            for (std::size_t i = 0; i < runs.size(); ++i)
            {
                const auto bc = scored (runs[i].raw, frames, beats);
                columns[i].m2m.push_back (bc.musicToMotion.score);
                columns[i].m2mu.push_back (bc.motionToMusic.score);
                columns[i].seconds += runs[i].seconds, columns[i].calls += runs[i].calls;
                const auto match = matchBeats (runs[i].beats, beats, double (frames) / layout::motionFps);
                std::printf (" %.3f/%.3f F %.2f %+.0fms", bc.musicToMotion.score, bc.motionToMusic.score, match.f,
                             1000.0 * match.offset);
                if (! o.out.empty())
                {
                    auto file = name;
                    std::replace (file.begin(), file.end(), '/', '-');
                    exportNpy ((fs::path (o.out) / (file + "." + columnFile (columns[i].name) + ".npy")).string(),
                               shownFrames (runs[i].raw, frames));
                }
            }
            std::printf ("  (%d frames)\n", frames);
            std::fflush (stdout);
        }
        printSummary (columns);
        return 0;
    }
    catch (const std::exception& e)
    {
        std::fprintf (stderr, "error: %s\n", e.what());
        return 1;
    }
}
