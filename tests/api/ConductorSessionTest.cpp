// ConductorSession: music that arrives over time (a plugin's capture), conducted without JUCE: the look-ahead held
// back while audio comes, the rest made when it stops, re-captured audio, host beats, the plugin's guidance knob.
#include "api/ConductorImpl.h"
#include "ictus/ConductorSession.h"
#include "ictus/Error.h"
#include "TinyModel.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

using namespace ictus;

namespace
{
std::unique_ptr<Conductor> tinyConductor (bool beatPhase, bool guidanceTrained = true)
{
    DiffusionModelConfig c;
    c.beatPhase = beatPhase;
    c.denoiser.musicFeats = c.conditionWidth();
    c.guidanceTrained = guidanceTrained;
    auto model = test::tinyDiffusionModel (c, 7);
    return makeConductor (model, "test:session", "0");
}

/** `seconds` of 22.05 kHz audio: a decaying 1 kHz click every `period` s over a quiet tone. */
std::vector<float> clicks (double seconds, double period = 0.5, float tone = 220.0f)
{
    std::vector<float> y (std::size_t (seconds * layout::sampleRate));
    for (std::size_t i = 0; i < y.size(); ++i)
    {
        const double t = double (i) / layout::sampleRate, since = std::fmod (t, period);
        y[i] = float (0.05 * std::sin (2 * M_PI * tone * t)
                      + 0.6 * std::exp (-since * 40.0) * std::sin (2 * M_PI * 1000.0 * t));
    }
    return y;
}

/** The first `end` samples of y as a session reads them (silence beyond y). */
SessionAudio audioOf (const std::vector<float>& y, std::int64_t end, std::int64_t changedFrom = -1)
{
    SessionAudio a;
    a.end = end;
    a.read = [&y] (std::int64_t start, std::int64_t count)
    {
        std::vector<float> out (std::size_t (count), 0.0f);
        for (std::int64_t i = 0; i < count; ++i)
            if (start + i < std::int64_t (y.size()))
                out[std::size_t (i)] = y[std::size_t (start + i)];
        return out;
    };
    a.changedFrom = changedFrom;
    return a;
}

Request quick()
{
    Request r;
    r.steps = 2;
    return r;
}

void waitForTheHostToStop()
{
    std::this_thread::sleep_for (std::chrono::milliseconds (350)); // the session's idle time is 300 ms
}

bool startsWith (const Motion& whole, const Motion& prefix)
{
    return whole.frames >= prefix.frames && std::equal (prefix.xy.begin(), prefix.xy.end(), whole.xy.begin());
}
} // namespace

TEST (ConductorSession, WhileAudioKeepsComingTheNewestHalfSecondIsOnlyLookAheadAndTheRestComesWhenItStops)
{
    auto conductor = tinyConductor (false);
    ConductorSession session (*conductor);
    const auto y = clicks (6.0);
    const int all = 6 * layout::motionFps;
    const auto playing = session.extend (Motion(), audioOf (y, std::int64_t (y.size())), all, quick(), false);
    EXPECT_LE (playing.frames, all - session.lookaheadFrames());
    EXPECT_GE (playing.frames, all - session.lookaheadFrames() - 3) << "only the STFT's latency more";
    waitForTheHostToStop();
    const auto stopped = session.extend (playing, audioOf (y, std::int64_t (y.size())), all, quick(), false);
    EXPECT_EQ (stopped.frames, all);
    EXPECT_TRUE (startsWith (stopped, playing)) << "the frames already made stay as they were";
}

TEST (ConductorSession, AShorterLookAheadHoldsBackFewerFramesAndOneOutOfRangeIsRefused)
{
    auto conductor = tinyConductor (false);
    const auto y = clicks (6.0);
    const int all = 6 * layout::motionFps;
    ConductorSession session (*conductor, 12);
    EXPECT_EQ (session.lookaheadFrames(), 12);
    const auto playing = session.extend (Motion(), audioOf (y, std::int64_t (y.size())), all, quick(), false);
    EXPECT_LE (playing.frames, all - 12);
    EXPECT_GE (playing.frames, all - 12 - 3) << "only the STFT's latency more";
    EXPECT_THROW (ConductorSession (*conductor, -1), Error);
    EXPECT_THROW (ConductorSession (*conductor, 3 * layout::motionFps + 1), Error);
}

TEST (ConductorSession, MoreAudioExtendsTheMotionWithoutChangingItsFramesAndTheTargetIsKept)
{
    auto conductor = tinyConductor (false);
    ConductorSession session (*conductor);
    const auto y = clicks (8.0);
    const auto first = session.extend (Motion(), audioOf (y, 4 * layout::sampleRate), 1000, quick(), false);
    ASSERT_GT (first.frames, 60);
    const auto more = session.extend (first, audioOf (y, 8 * layout::sampleRate), 1000, quick(), false);
    EXPECT_GT (more.frames, first.frames + 100);
    EXPECT_TRUE (startsWith (more, first));
    EXPECT_EQ (session.extend (more, audioOf (y, 8 * layout::sampleRate), more.frames, quick(), false).xy, more.xy)
        << "nothing to do at the target";
    const auto capped =
        ConductorSession (*conductor).extend (Motion(), audioOf (y, 8 * layout::sampleRate), 50, quick(), false);
    EXPECT_EQ (capped.frames, 50);
}

TEST (ConductorSession, AudioCapturedAgainIsHeardAfreshAsANewSessionWouldHearIt)
{
    auto conductor = tinyConductor (false);
    const auto a = clicks (5.0, 0.5), b = clicks (5.0, 0.37, 330.0f);
    const auto end = std::int64_t (a.size());
    ConductorSession session (*conductor);
    const auto onA = session.extend (Motion(), audioOf (a, end), 1000, quick(), false);
    const auto onB = session.extend (Motion(), audioOf (b, end, 0), 1000, quick(), false);
    const auto fresh = ConductorSession (*conductor).extend (Motion(), audioOf (b, end), 1000, quick(), false);
    EXPECT_EQ (onB.xy, fresh.xy);
    EXPECT_NE (onB.xy, onA.xy);
}

TEST (ConductorSession, HostBeatsAreFollowedWhenAskedByAModelThatFollowsBeats)
{
    auto conductor = tinyConductor (true);
    const auto y = clicks (8.0);
    BeatGrid host;
    for (double t = 0.1; t < 8.0; t += 0.61)
        host.seconds.push_back (t);
    auto audio = audioOf (y, std::int64_t (y.size()));
    audio.hostBeats = [&] (double from, double to)
    {
        BeatGrid g;
        for (double t : host.seconds)
            if (t >= from && t < to)
                g.seconds.push_back (t);
        return g;
    };
    ConductorSession following (*conductor);
    following.extend (Motion(), audio, 1000, quick(), true);
    const auto followed = following.followedBeats().seconds;
    ASSERT_GE (followed.size(), 10u);
    for (std::size_t i = 0; i < followed.size(); ++i)
        EXPECT_DOUBLE_EQ (followed[i], host.seconds[i]);
    ConductorSession finding (*conductor);
    finding.extend (Motion(), audio, 1000, quick(), false);
    EXPECT_NE (finding.followedBeats().seconds, followed) << "without the host's tempo it finds its own beats";
    const auto noBeats = tinyConductor (false);
    ConductorSession plain (*noBeats);
    plain.extend (Motion(), audio, 1000, quick(), true);
    EXPECT_TRUE (plain.followedBeats().seconds.empty()) << "a model without the beat phase follows none";
}

TEST (ConductorSession, AGuidanceTheModelWasNotTrainedForIsLeftOutWhereTheConductorRefusesIt)
{
    auto conductor = tinyConductor (false, false);
    const auto y = clicks (4.0);
    auto r = quick();
    r.guidance = 2.0f;
    ConductorSession session (*conductor);
    const auto motion = session.extend (Motion(), audioOf (y, std::int64_t (y.size())), 1000, r, false);
    EXPECT_GT (motion.frames, 0);
    auto plain = quick();
    plain.guidance = 1.0f;
    EXPECT_EQ (
        ConductorSession (*conductor).extend (Motion(), audioOf (y, std::int64_t (y.size())), 1000, plain, false).xy,
        motion.xy);
    EXPECT_THROW (conductor->generate (y, layout::sampleRate, r), Error)
        << "the one-shot path says the guidance is wrong";
}

TEST (ConductorSession, ConductingAgainOverTheSameAudioKeepsItsMelAndMakesWhatAFreshHearingMakes)
{
    auto conductor = tinyConductor (false);
    const auto y = clicks (8.0);
    const auto end = std::int64_t (y.size());
    const int all = 8 * layout::motionFps;
    ConductorSession session (*conductor);
    Motion streamed;
    for (std::int64_t e = layout::sampleRate / 2; e <= end; e += layout::sampleRate / 2) // as a host plays
        streamed = session.extend (streamed, audioOf (y, e), int (e / samplesPerMotionFrame), quick(), false);
    waitForTheHostToStop();
    streamed = session.extend (streamed, audioOf (y, end), all, quick(), false);
    ASSERT_EQ (streamed.frames, all);
    EXPECT_EQ (session.melSamplesHeard(), end) << "each sample heard once while streaming";

    const Motion before { 60, { streamed.xy.begin(), streamed.xy.begin() + 60 * layout::joints * 2 } };
    auto again = audioOf (y, end);
    again.reconducting = true;
    const auto refined = session.extend (before, again, all, quick(), false);
    EXPECT_EQ (refined.frames, all) << "the stream's end is known: nothing held back";
    EXPECT_EQ (session.melSamplesHeard(), end) << "the mel kept, not made again";

    ConductorSession fresh (*conductor); // the whole take heard in one piece, then conducted again the same way
    fresh.extend (streamed, audioOf (y, end), all, quick(), false);
    waitForTheHostToStop();
    EXPECT_EQ (fresh.extend (before, again, all, quick(), false).xy, refined.xy);

    ConductorSession hearing (*conductor); // the same cut back, not said to be re-conducting: taken as new audio
    hearing.extend (streamed, audioOf (y, end), all, quick(), false);
    waitForTheHostToStop();
    hearing.extend (before, audioOf (y, end), all, quick(), false);
    EXPECT_EQ (hearing.melSamplesHeard(), 2 * end);
}
