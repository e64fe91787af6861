#include "synth/Mastering.h"

#include "synth/Random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace ictus::synth;

namespace
{

constexpr int rate = 44100;

double db (double x)
{
    return 20 * std::log10 (x);
}

/** A 1 kHz sine (the same in both channels) of a peak amplitude per stretch: {seconds, amplitude}... */
StereoAudio sineStretches (const std::vector<std::pair<double, double>>& stretches, double hz = 1000)
{
    StereoAudio a;
    a.sampleRate = rate;
    for (const auto& [seconds, amplitude] : stretches)
        for (int i = 0; i < int (seconds * rate); ++i)
            a.left.push_back (float (amplitude * std::sin (2 * M_PI * hz * double (a.left.size()) / rate)));
    a.right = a.left;
    return a;
}

double rmsOf (const std::vector<float>& x, double from, double to)
{
    double sum = 0;
    const auto a = std::size_t (from * rate), b = std::size_t (to * rate);
    for (std::size_t i = a; i < b; ++i)
        sum += double (x[i]) * x[i];
    return std::sqrt (sum / double (b - a));
}

double peakOf (const std::vector<float>& x, double from, double to)
{
    float p = 0;
    for (auto i = std::size_t (from * rate); i < std::size_t (to * rate); ++i)
        p = std::max (p, std::fabs (x[i]));
    return p;
}

/** Music-like test audio: noise bursts of varied level with gaps, different in the two channels. */
StereoAudio bursts (uint64_t seed, double seconds = 12)
{
    Random rng (seed);
    StereoAudio a;
    a.sampleRate = rate;
    double level = 0.1;
    for (int i = 0; i < int (seconds * rate); ++i)
    {
        if (i % (rate / 4) == 0)
            level = rng.chance (0.2) ? 0.0 : rng.logUniform (0.003, 0.3);
        const double swell = 0.5 + 0.5 * std::sin (2 * M_PI * i / (0.25 * rate));
        a.left.push_back (float (level * swell * rng.normal()));
        a.right.push_back (float (level * swell * rng.normal()));
    }
    return a;
}

} // namespace

TEST (SynthMastering, CompressorLowersALoudBurstByItsRatioAboveThreshold)
{
    // 0.5 s at -40 dBFS, 1 s at -6 dBFS peak, 1 s at -40 again; threshold -30 dBFS: in the burst's settled second half
    // the level above the threshold is the input's divided by the ratio (RMS for the RMS detector, peak for the peak
    // follower), within 0.5 dB; the quiet end, below the threshold, is back to unity gain once released.
    const double threshold = -30;
    for (bool rms : { true, false })
        for (double ratio : { 2.0, 4.0, 8.0 })
        {
            StereoAudio audio = sineStretches ({ { 0.5, 0.01 }, { 1.0, 0.5 }, { 1.0, 0.01 } });
            const StereoAudio input = audio;
            Compressor c;
            c.active = true, c.rms = rms, c.ratio = ratio, c.attackMs = 5, c.releaseMs = 60;
            compress (audio, c, threshold);
            auto level = rms ? rmsOf : peakOf;
            const double in = db (level (input.left, 1.0, 1.5)), out = db (level (audio.left, 1.0, 1.5));
            EXPECT_NEAR (out - threshold, (in - threshold) / ratio, 0.5)
                << (rms ? "rms" : "peak") << " ratio " << ratio;
            EXPECT_NEAR (db (rmsOf (audio.left, 2.2, 2.5)), db (rmsOf (input.left, 2.2, 2.5)), 0.1);
            EXPECT_EQ (audio.left, audio.right);
        }
}

TEST (SynthMastering, LimiterKeepsEverySampleUnderTheCeilingAndLeavesQuietPartsAlone)
{
    for (uint64_t seed = 0; seed < 4; ++seed)
    {
        StereoAudio audio = bursts (seed);
        for (float& v : audio.left) // peaks up to 20 dB over the ceiling
            v *= 10.0f;
        const StereoAudio input = audio;
        Limiter l;
        l.active = true, l.ceilingDb = -1.0 - double (seed), l.lookaheadMs = 2 + double (seed), l.releaseMs = 50;
        limit (audio, l);
        const float ceiling = float (std::pow (10.0, l.ceilingDb / 20));
        // where the input was last and will next be over the ceiling
        const std::size_t n = audio.left.size();
        std::vector<long> lastLoud (n), nextLoud (n);
        auto loud = [&] (std::size_t i)
        { return std::max (std::fabs (input.left[i]), std::fabs (input.right[i])) > ceiling; };
        for (std::size_t i = 0; i < n; ++i)
            lastLoud[i] = loud (i) ? long (i) : (i > 0 ? lastLoud[i - 1] : -long (n));
        for (std::size_t i = n; i-- > 0;)
            nextLoud[i] = loud (i) ? long (i) : (i + 1 < n ? nextLoud[i + 1] : 2 * long (n));
        int untouched = 0, quiet = 0;
        for (std::size_t i = 0; i < n; ++i)
        {
            ASSERT_LE (std::fabs (audio.left[i]), ceiling) << i;
            ASSERT_LE (std::fabs (audio.right[i]), ceiling) << i;
            // quiet: 0.5 s (10 release time constants) after anything over the ceiling and beyond the look-ahead of the
            // next
            if (long (i) - lastLoud[i] >= rate / 2 && nextLoud[i] - long (i) > rate / 100)
            {
                ++quiet;
                untouched += std::fabs (audio.left[i] - input.left[i]) <= 1e-4f * std::fabs (input.left[i]) + 1e-9f;
            }
        }
        EXPECT_GT (quiet, rate / 2);
        EXPECT_GE (untouched, quiet * 99 / 100);
    }
}

TEST (SynthMastering, FullScale997HzSineInOneChannelReadsMinus3LufsAsBs1770Says)
{
    for (int r : { 48000, 44100 })
    {
        StereoAudio a;
        a.sampleRate = r;
        for (int i = 0; i < 5 * r; ++i)
            a.left.push_back (float (std::sin (2 * M_PI * 997.0 * i / r)));
        a.right.assign (a.left.size(), 0.0f);
        EXPECT_NEAR (integratedLoudness (a), -3.01, 0.05) << r << " Hz";
    }
}

TEST (SynthMastering, LoudnessNormalisationHitsItsTarget)
{
    for (double target : { -30.0, -23.0, -14.0 })
    {
        StereoAudio audio = bursts (uint64_t (-target));
        normaliseLoudness (audio, target);
        EXPECT_NEAR (integratedLoudness (audio), target, 0.5);
    }
    // The whole mastering with a limiter (and a compressor in half of them): the target within 0.5 dB, under the
    // ceiling.
    int checked = 0;
    for (uint64_t seed = 0; checked < 6; ++seed)
    {
        Mastering m = drawMastering (mixSeed (seed));
        if (! m.loudness || ! m.limiter.active)
            continue;
        ++checked;
        StereoAudio audio = bursts (seed);
        EXPECT_TRUE (master (audio, m));
        EXPECT_NEAR (integratedLoudness (audio), m.loudnessLufs, 0.5) << "seed " << seed;
        const float ceiling = float (std::pow (10.0, m.limiter.ceilingDb / 20));
        EXPECT_LE (peakOf (audio.left, 0, 12), ceiling);
        EXPECT_LE (peakOf (audio.right, 0, 12), ceiling);
    }
}

TEST (SynthMastering, MasteredAudioStaysFiniteAndWithinFullScale)
{
    int levelled = 0;
    for (uint64_t seed = 0; seed < 24; ++seed)
    {
        const Mastering m = drawMastering (mixSeed (seed + 1000));
        StereoAudio audio = bursts (seed, 4);
        levelled += master (audio, m) ? 1 : 0;
        EXPECT_EQ (master (audio, Mastering {}), false)
            << "all off: nothing to do, the chain's peak level sets the level";
        for (const auto* ch : { &audio.left, &audio.right })
            for (float v : *ch)
                ASSERT_TRUE (std::isfinite (v) && std::fabs (v) <= 1.0f) << "seed " << seed;
    }
    EXPECT_GT (levelled, 4);
    EXPECT_LT (levelled, 20);
}
