#pragma once

// Helpers shared by the audio tests: WAV writing, signal generation, ffmpeg CLI, comparisons.

#include "TestSupport.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace ictus::test
{

/** Writes interleaved samples as a WAV file: 16-bit PCM (float32 when asFloat). */
inline void writeWav (const std::string& path, const std::vector<float>& samples, int rate, int channels,
                      bool asFloat = false)
{
    std::ofstream f (path, std::ios::binary);
    const auto u32 = [&f] (uint32_t v) { f.write (reinterpret_cast<const char*> (&v), 4); };
    const auto u16 = [&f] (uint16_t v) { f.write (reinterpret_cast<const char*> (&v), 2); };
    const uint16_t bytes = asFloat ? 4 : 2;
    const auto dataBytes = uint32_t (samples.size() * bytes);
    f.write ("RIFF", 4);
    u32 (36 + dataBytes);
    f.write ("WAVEfmt ", 8);
    u32 (16);
    u16 (asFloat ? 3 : 1);
    u16 (uint16_t (channels));
    u32 (uint32_t (rate));
    u32 (uint32_t (rate * channels * bytes));
    u16 (uint16_t (channels * bytes));
    u16 (uint16_t (bytes * 8));
    f.write ("data", 4);
    u32 (dataBytes);
    for (float s : samples)
    {
        if (asFloat)
            f.write (reinterpret_cast<const char*> (&s), 4);
        else
            u16 (uint16_t (int16_t (std::lround (std::max (-1.0f, std::min (s, 32767.0f / 32768.0f)) * 32768.0f))));
    }
}

/** A sine of the given frequency, amplitude and length. */
inline std::vector<float> sine (double hz, double amplitude, std::size_t n, int rate, double phase = 0.0)
{
    std::vector<float> y (n);
    for (std::size_t i = 0; i < n; ++i)
        y[i] = float (amplitude * std::sin (2.0 * M_PI * hz * double (i) / rate + phase));
    return y;
}

/** Runs a shell command quietly; true when it exits 0. */
inline bool run (const std::string& command)
{
    return std::system ((command + " >/dev/null 2>&1").c_str()) == 0;
}

/** Converts a file with the ffmpeg CLI (extra = codec options); true on success. */
inline bool ffmpegConvert (const std::string& in, const std::string& out, const std::string& extra = {})
{
    return run ("ffmpeg -nostdin -y -loglevel error -i '" + in + "' " + extra + " '" + out + "'");
}

/** The largest absolute difference over the common length. */
inline double maxAbsDiff (const std::vector<float>& a, const std::vector<float>& b, std::size_t from = 0,
                          std::size_t to = SIZE_MAX)
{
    double worst = 0.0;
    for (std::size_t i = from; i < std::min ({ a.size(), b.size(), to }); ++i)
        worst = std::max (worst, std::abs (double (a[i]) - double (b[i])));
    return worst;
}

/** The mean absolute difference over the common length. */
inline double meanAbsDiff (const std::vector<float>& a, const std::vector<float>& b, std::size_t from = 0,
                           std::size_t to = SIZE_MAX)
{
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = from; i < std::min ({ a.size(), b.size(), to }); ++i, ++n)
        sum += std::abs (double (a[i]) - double (b[i]));
    return n > 0 ? sum / double (n) : 0.0;
}

/** RMS of y[from, to). */
inline double rms (const std::vector<float>& y, std::size_t from = 0, std::size_t to = SIZE_MAX)
{
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = from; i < std::min (y.size(), to); ++i, ++n)
        sum += double (y[i]) * double (y[i]);
    return n > 0 ? std::sqrt (sum / double (n)) : 0.0;
}

/** Amplitude of the component at hz in y[from, to) (a single-bin DFT, exact for whole periods). */
inline double toneAmplitude (const std::vector<float>& y, double hz, int rate, std::size_t from, std::size_t to)
{
    double re = 0.0, im = 0.0;
    for (std::size_t i = from; i < to; ++i)
    {
        const double w = 2.0 * M_PI * hz * double (i) / rate;
        re += y[i] * std::cos (w);
        im += y[i] * std::sin (w);
    }
    return 2.0 * std::sqrt (re * re + im * im) / double (to - from);
}

/** Deterministic "real-ish" music: a chord progression of harmonic tones with note attacks, a 2-s quiet intro,
    a crescendo to a loud middle and a softer end, a kick-like click every 0.5 s and a little noise. */
inline std::vector<float> synthMusic (double seconds, int rate)
{
    const std::size_t n = std::size_t (seconds * rate);
    std::vector<float> y (n, 0.0f);
    const double chords[4][3] = {
        { 261.63, 329.63, 392.0 }, { 220.0, 261.63, 329.63 }, { 174.61, 220.0, 261.63 }, { 196.0, 246.94, 293.66 }
    };
    uint32_t seed = 12345;
    for (std::size_t i = 0; i < n; ++i)
    {
        const double t = double (i) / rate, beat = std::fmod (t, 0.5), bar = std::fmod (t, 2.0);
        const auto& chord = chords[int (t / 2.0) % 4];
        const double level =
            t < 2.0 ? 0.03 : 0.05 + 0.6 * std::exp (-std::pow ((t - 0.55 * seconds) / (0.2 * seconds), 2.0));
        double v = 0.0;
        for (double f : chord)
            for (int h = 1; h <= 5; ++h)
                v += std::sin (2.0 * M_PI * f * h * t) / (h * h);
        v *= level * (0.6 + 0.4 * std::exp (-bar * 3.0)) / 3.0;
        v += level * 0.8 * std::sin (2.0 * M_PI * 60.0 * beat) * std::exp (-beat * 30.0);
        seed = seed * 1664525u + 1013904223u;
        v += level * 0.02 * (double (seed >> 8) / double (1u << 24) - 0.5);
        y[i] = float (v);
    }
    return y;
}

} // namespace ictus::test
