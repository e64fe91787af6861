// The front door's Request and Result: defaults decided in one place (guidance by the model's training), one clear
// error per option, the excerpt and its beats, the motion as presented and raw, audio from a file or from samples.
#include "api/ConductorImpl.h"
#include "api/RequestRules.h"
#include "ictus/Error.h"
#include "ictus/Presentation.h"
#include "TestSupport.h"
#include "TinyModel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>

using namespace ictus;

namespace
{
std::unique_ptr<Conductor> tinyConductor (bool guidanceTrained, bool beatPhase = false)
{
    DiffusionModelConfig c;
    c.guidanceTrained = guidanceTrained;
    c.beatPhase = beatPhase;
    c.denoiser.musicFeats = c.conditionWidth();
    return makeConductor (test::tinyDiffusionModel (c, 9), "test:request", "0");
}

MelFrames mel (int frames)
{
    return test::sineMel (frames, 0.013f);
}

std::vector<float> tone (double seconds, int rate)
{
    std::vector<float> y (std::size_t (seconds * rate));
    for (std::size_t i = 0; i < y.size(); ++i)
        y[i] = float (0.3 * std::sin (2 * M_PI * 440.0 * double (i) / rate)
                      * (1.0 + std::sin (2 * M_PI * 2.0 * double (i) / rate)));
    return y;
}

/** Writes mono 32-bit float samples as a WAV file (format 3, IEEE float), NaN and all. */
void writeFloatWav (const std::string& path, const std::vector<float>& y, int rate)
{
    std::ofstream out (path, std::ios::binary);
    const auto put = [&] (std::uint32_t v, int bytes) { out.write (reinterpret_cast<const char*> (&v), bytes); };
    const auto data = std::uint32_t (y.size() * 4);
    out.write ("RIFF", 4), put (36 + data, 4), out.write ("WAVEfmt ", 8), put (16, 4), put (3, 2), put (1, 2);
    put (std::uint32_t (rate), 4), put (std::uint32_t (rate * 4), 4), put (4, 2), put (32, 2);
    out.write ("data", 4), put (data, 4);
    out.write (reinterpret_cast<const char*> (y.data()), std::streamsize (data));
}

Request quick()
{
    Request r;
    r.steps = 2;
    return r;
}

using test::expectErrorMentioning;
} // namespace

TEST (Request, GuidanceIsTheModelsDefaultUnlessGivenAndRefusedWhereTheModelWasNotTrainedForIt)
{
    const auto trained = tinyConductor (true), plain = tinyConductor (false);
    EXPECT_EQ (trained->guidanceFor (Request {}), suggestedGuidance);
    EXPECT_EQ (plain->guidanceFor (Request {}), 1.0f);
    auto r = quick();
    r.guidance = 3.5f;
    EXPECT_EQ (trained->guidanceFor (r), 3.5f);
    expectErrorMentioning ([&] { plain->guidanceFor (r); }, "guidance must be 1");
    EXPECT_EQ (trained->generate (mel (300), quick()).guidance, suggestedGuidance) << "the result says what was used";
}

TEST (Request, StepsAreDefaultStepsOrADistilledModelsOwnScheduleUnlessGiven)
{
    DiffusionModelConfig c;
    EXPECT_EQ (resolvedSteps (Request {}, c), defaultSteps);
    EXPECT_TRUE (longFormOptions (Request {}, c).sample.timesteps.empty()) << "respaced: no schedule of its own";
    c.distilled = DistilledSampling { { 999, 749, 499, 249 }, 2.0f, "teacher.ictus", "" };
    EXPECT_EQ (resolvedSteps (Request {}, c), 4);
    EXPECT_EQ (longFormOptions (Request {}, c).sample.timesteps, c.distilled->timesteps);
    auto r = quick();
    r.steps = 4; // its own count: its own schedule
    EXPECT_EQ (longFormOptions (r, c).sample.timesteps, c.distilled->timesteps);
    r.steps = 10; // more steps when asked: respaced as for any model
    EXPECT_EQ (resolvedSteps (r, c), 10);
    EXPECT_TRUE (longFormOptions (r, c).sample.timesteps.empty());
    const auto conductor = tinyConductor (false);
    EXPECT_EQ (conductor->info().ownSteps, 0);
    EXPECT_EQ (conductor->generate (mel (300), quick()).steps, 2) << "the result says what was used";
}

TEST (Request, EachOptionOutOfRangeIsRefusedWithItsOwnMessage)
{
    const auto c = tinyConductor (true);
    const std::vector<std::pair<std::function<void (Request&)>, std::string>> cases {
        { [] (Request& r) { r.steps = 0; }, "steps must be in 1..1000" },
        { [] (Request& r) { r.guidance = 25.0f; }, "guidance must be in [0, 20]" },
        { [] (Request& r) { r.guidanceLow = 0.6f, r.guidanceHigh = 0.4f; }, "guidance interval" },
        { [] (Request& r) { r.eta = 2.0f; }, "eta must be in [0, 1]" },
        { [] (Request& r) { r.windowFrames = 100000; }, "window of 100000 frames" },
        { [] (Request& r) { r.overlapFrames = -1; }, "overlap" },
        { [] (Request& r) { r.untilFrame = -5; }, "untilFrame" },
        { [] (Request& r) {
             r.beats.seconds = { 2.0, 1.0 };
         },
          "ascending" },
    };
    for (const auto& [change, words] : cases)
    {
        auto r = quick();
        change (r);
        expectErrorMentioning ([&] { c->extend (Motion(), mel (300), r); }, words);
    }
    auto excerpt = quick();
    excerpt.start = 1.0;
    expectErrorMentioning ([&] { c->generate (mel (300), excerpt); }, "a mel is conducted whole");
    excerpt.start = -1.0;
    expectErrorMentioning ([&] { Conductor::listen (tone (2.0, 22050), 22050, excerpt); }, "start and duration");
    expectErrorMentioning ([&] { Conductor::listen (tone (2.0, 22050), 22050.5, quick()); }, "sample rate");
}

TEST (Request, GivenBeatsAreMovedToTheExcerptAndRefusedByAModelThatDoesNotFollowThem)
{
    const auto follower = tinyConductor (true, true);
    const auto y = tone (8.0, 22050);
    auto r = quick();
    r.start = 2.0;
    r.duration = 4.0;
    for (double t = 0.25; t < 8.0; t += 0.5)
        r.beats.seconds.push_back (t);
    const auto result = follower->generate (y, 22050, r);
    ASSERT_FALSE (result.beats.seconds.empty());
    EXPECT_DOUBLE_EQ (result.beats.seconds.front(), -0.75) << "beats from a second before the excerpt on, in its time";
    EXPECT_DOUBLE_EQ (result.beats.seconds[3], 0.75);
    expectErrorMentioning ([&] { tinyConductor (true)->generate (y, 22050, r); }, "does not follow beats");
    r.beats.seconds = { 0.1, 0.2 };
    expectErrorMentioning ([&] { follower->generate (y, 22050, r); }, "fewer than two of the given beats");
    r.beats.seconds = { 100.0, 200.0, 300.0 }; // after the excerpt: none of them is in the music conducted
    expectErrorMentioning ([&] { follower->generate (y, 22050, r); },
                           "lie in or beside the music conducted (2 to 6 s): 0");
    r.beats.seconds = { 1.1, 2.6, 4.1, 5.6, 7.1 }; // 40 bpm: one beat in a 1 s excerpt, its neighbours beside it
    r.duration = 1.0;
    EXPECT_NO_THROW (follower->generate (y, 22050, r));
}

TEST (Request, ADistilledModelTakesTheGuidanceInItsWeightsByNameAndRefusesAnotherOrAnIntervalSayingWhy)
{
    DiffusionModelConfig c;
    c.distilled = DistilledSampling { { 999, 749, 499, 249 }, 2.0f, "full.ictus", "" };
    Request r;
    EXPECT_EQ (resolvedGuidance (r, c), 1.0f) << "sampled unguided: the guidance is in its weights";
    r.guidance = 2.0f;
    EXPECT_EQ (resolvedGuidance (r, c), 1.0f) << "--guidance 2 names the guidance it has";
    EXPECT_EQ (conductedGuidance (r, c), 2.0f) << "what it conducts at, as generate prints and evaluate records";
    r.guidance = 3.0f;
    expectErrorMentioning ([&] { resolvedGuidance (r, c); },
                           "distilled student with guidance 2 folded into its weights");
    expectErrorMentioning ([&] { resolvedGuidance (r, c); }, "(got 3; the many-step model it was distilled from");
    r.guidance = 1.0f; // no guidance: it has 2 in its weights, so asking for none is refused, not ignored
    expectErrorMentioning ([&] { resolvedGuidance (r, c); }, "conducts at that guidance only (got 1;");
    r.guidance.reset();
    r.guidanceLow = 0.5f;
    expectErrorMentioning ([&] { validateRequest (r, c); },
                           "a guidance interval needs a model trained for guidance; this one has its guidance in its "
                           "weights (got [0.5, 1])");
    c.guidanceTrained = true;
    EXPECT_NO_THROW (validateRequest (r, c));
    c.guidanceTrained = false;
    r.guidanceLow = 0.0f;
    r.alwaysGuided = { 7, 9 };
    expectErrorMentioning ([&] { validateRequest (r, c); },
                           "always-guided keypoints need a model trained for guidance; this one has its guidance in "
                           "its weights");
    r.alwaysGuided.clear();
    r.guidance = 3.0f;
    c.distilled.reset();
    expectErrorMentioning ([&] { resolvedGuidance (r, c); }, "guidance must be 1");
}

TEST (Request, AlwaysGuidedKeypointsGoToTheSamplerWithAGuidedLimitedIntervalAndAreRefusedWhereTheyChangeNothing)
{
    DiffusionModelConfig c;
    c.guidanceTrained = true;
    Request r;
    r.guidanceHigh = 0.5f;
    r.alwaysGuided = { 7, 9 };
    EXPECT_EQ (longFormOptions (r, c).sample.alwaysGuided, r.alwaysGuided) << "passed to the sampler";
    r.alwaysGuided = { 7, 13 };
    expectErrorMentioning ([&] { validateRequest (r, c); }, "an always-guided keypoint must be in 0..12, got 13");
    r.alwaysGuided = { 7, 9 };
    r.guidance = 1.0f;
    expectErrorMentioning ([&] { validateRequest (r, c); }, "always-guided keypoints change nothing with guidance 1");
    r.guidance.reset();
    r.guidanceHigh = 1.0f;
    expectErrorMentioning ([&] { validateRequest (r, c); },
                           "change nothing when every step is guided (no limited interval)");
    c.guidanceTrained = false; // the interval at every step: what is refused is the keypoints
    expectErrorMentioning ([&] { validateRequest (r, c); },
                           "need a model trained for guidance; this one samples without guidance");
}

TEST (Request, AudioTooShortOrNotNumbersIsRefusedNamingWhatIsWrong)
{
    expectErrorMentioning ([&] { Conductor::listen (tone (0.02, 22050), 22050, quick()); },
                           "too short to conduct: 0.02 s of audio (at least 0.04 s)");
    auto y = tone (2.0, 22050);
    y[22050] = std::nanf (""); // one second in
    const auto path = test::tempDir ("request-nan") + "/nan.wav";
    writeFloatWav (path, y, 22050);
    expectErrorMentioning ([&] { Conductor::listen (path, quick()); }, "nan.wav: the audio holds samples that are not "
                                                                       "numbers (NaN or infinite), the first at 1 s");
    expectErrorMentioning ([&] { Conductor::listen (y, 22050, quick()); }, "NaN or infinite");
}

TEST (Conductor, GenerateGivesTheMotionAsPresentedAndAsMadeWithTheBeatsItFollowed)
{
    const auto c = tinyConductor (true, true);
    const auto result = c->generate (mel (450), quick());
    EXPECT_EQ (result.raw.frames, 150);
    EXPECT_EQ (result.motion.xy, presentMotion (result.raw, {}).xy) << "smoothed and limbs held by default";
    EXPECT_NE (result.motion.xy, result.raw.xy);
    EXPECT_EQ (result.beats.seconds, c->followedBeats (mel (450), quick()).seconds);
    auto unpresented = quick();
    unpresented.smooth = unpresented.holdLimbs = false;
    EXPECT_EQ (c->generate (mel (450), unpresented).motion.xy, result.raw.xy);
    EXPECT_EQ (c->extend (Motion(), mel (450), quick()).xy, result.raw.xy)
        << "the streaming path's first call is the same";
}

TEST (Conductor, SamplesAtAnyRateAndAFileGiveTheMusicOfTheExcerpt)
{
    auto r = quick();
    r.start = 1.0;
    r.duration = 2.0;
    const auto at44 = Conductor::listen (tone (5.0, 44100), 44100, r);
    EXPECT_EQ (at44.mel.frames, 180);
    EXPECT_DOUBLE_EQ (at44.start, 1.0);
    EXPECT_NEAR (at44.seconds, 2.0, 1e-3);
    const auto at22 = Conductor::listen (tone (5.0, 22050), 22050, r);
    ASSERT_EQ (at22.mel.frames, 180);
    double largest = 0.0;
    for (std::size_t i = 0; i < at22.mel.values.size(); ++i)
        largest = std::max (largest, double (std::abs (at22.mel.values[i] - at44.mel.values[i])));
    EXPECT_LT (largest, 0.05) << "the same music at either rate";
    r.start = 10.0;
    expectErrorMentioning ([&] { Conductor::listen (tone (5.0, 22050), 22050, r); }, "nothing to conduct");
    expectErrorMentioning ([&] { Conductor::listen (test::repoPath ("no/such/file.wav"), quick()); },
                           "no/such/file.wav");
    const auto example = Conductor::listen (
        test::repoPath ("resources/example/example.ogg"), r =
                                                              []
                                                          {
                                                              Request e;
                                                              e.duration = 3.0;
                                                              return e;
                                                          }());
    EXPECT_EQ (example.mel.frames, 270);
}
