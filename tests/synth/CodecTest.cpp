#include "synth/Codec.h"

#include "synth/Random.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ictus::synth;

namespace
{

constexpr int rate = 44100;

/** 6 s of music-like test audio: a chord of decaying notes struck every 0.5 s over pink-ish noise. */
StereoAudio testAudio()
{
    Random rng (4);
    StereoAudio a;
    a.sampleRate = rate;
    double brown = 0;
    for (int i = 0; i < 6 * rate; ++i)
    {
        const double t = double (i) / rate, since = std::fmod (t, 0.5);
        double v = 0;
        for (double hz : { 220.0, 277.2, 329.6, 1760.0 })
            v += 0.15 * std::exp (-6 * since) * std::sin (2 * M_PI * hz * t);
        brown = 0.98 * brown + 0.02 * rng.normal();
        a.left.push_back (float (v + 0.05 * rng.normal() + brown));
        a.right.push_back (float (0.8 * v + 0.05 * rng.normal() - brown));
    }
    return a;
}

/** The lag (samples, in [-range, range]) at which b best matches a. */
int bestLag (const std::vector<float>& a, const std::vector<float>& b, int range)
{
    int best = 0;
    double bestSum = -1e300;
    for (int lag = -range; lag <= range; ++lag)
    {
        double sum = 0;
        for (std::size_t i = std::size_t (range); i + std::size_t (range) < a.size(); i += 3)
            sum += double (a[i]) * b[std::size_t (long (i) + lag)];
        if (sum > bestSum)
            bestSum = sum, best = lag;
    }
    return best;
}

/** The signal-to-error ratio of x against the reference, in dB. */
double snrDb (const std::vector<float>& reference, const std::vector<float>& x)
{
    double s = 0, e = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        s += double (reference[i]) * reference[i], e += (double (x[i]) - reference[i]) * (double (x[i]) - reference[i]);
    return 10 * std::log10 (s / e);
}

} // namespace

TEST (SynthCodec, RoundTripKeepsLengthAndAlignmentAndIsLossy)
{
    const StereoAudio input = testAudio();
    for (LossyCodec codec : { LossyCodec::mp3, LossyCodec::aac })
        for (int kbps : { 64, 160 })
        {
            StereoAudio audio = input;
            lossyRoundTrip (audio, codec, kbps);
            ASSERT_EQ (audio.left.size(), input.left.size());
            ASSERT_EQ (audio.right.size(), input.right.size());
            EXPECT_EQ (bestLag (input.left, audio.left, 1500), 0)
                << codecName (codec) << " " << kbps << ": the priming is removed";
            EXPECT_EQ (bestLag (input.right, audio.right, 1500), 0) << codecName (codec) << " " << kbps;
            const double snr = snrDb (input.left, audio.left);
            EXPECT_GT (snr, 8.0) << codecName (codec) << " " << kbps << ": still the same music";
            EXPECT_LT (snr, 60.0) << codecName (codec) << " " << kbps << ": and lossy";
            for (const auto* ch : { &audio.left, &audio.right })
                for (float v : *ch)
                    ASSERT_TRUE (std::isfinite (v) && std::fabs (v) <= 1.0f);
            StereoAudio again = input;
            lossyRoundTrip (again, codec, kbps);
            EXPECT_EQ (again.left, audio.left) << "the same input gives the same output";
        }
    StereoAudio untouched = input;
    lossyRoundTrip (untouched, LossyCodec::none, 128);
    EXPECT_EQ (untouched.left, input.left);
}

TEST (SynthCodec, EveryRenderRateRoundTripsAligned)
{
    // MP3 at 22.05 kHz (MPEG-2, its bit rate held to 160), 30 kHz (no codec has it: through 48 kHz), 96 kHz (AAC has
    // it)
    for (int r : { 22050, 30000, 96000 })
        for (LossyCodec codec : { LossyCodec::mp3, LossyCodec::aac })
        {
            StereoAudio input;
            input.sampleRate = r;
            for (int i = 0; i < 2 * r; ++i)
                input.left.push_back (float (0.3 * std::sin (2 * M_PI * 440.0 * i / r)
                                             * std::exp (-3.0 * std::fmod (double (i) / r, 0.5))));
            input.right = input.left;
            StereoAudio audio = input;
            lossyRoundTrip (audio, codec, 256);
            ASSERT_EQ (audio.left.size(), input.left.size()) << r << " " << codecName (codec);
            EXPECT_EQ (bestLag (input.left, audio.left, 1500), 0) << r << " " << codecName (codec);
            EXPECT_GT (snrDb (input.left, audio.left), 8.0) << r << " " << codecName (codec);
        }
}
