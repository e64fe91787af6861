// decode + resample + mel for 60 s of 44.1 kHz stereo audio (issue 2's target: under 0.2 s on 2 cores), and each
// stage alone. The WAV is written at start-up into the temporary folder.

#include "audio/AudioDecoder.h"
#include "audio/MelSpectrogram.h"
#include "audio/Resampler.h"
#include "audio/StreamingMel.h"
#include "core/Threads.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace
{
constexpr int rate = 44100;
constexpr int seconds = 60;

/** Writes 60 s of 16-bit stereo: two detuned harmonic tones with a beat and some noise. */
std::string writeTestWav()
{
    const auto path =
        (std::filesystem::temp_directory_path() / ("ictus-bench-audio-" + std::to_string (::getpid()) + ".wav"))
            .string();
    std::ofstream f (path, std::ios::binary);
    const auto u32 = [&f] (uint32_t v) { f.write (reinterpret_cast<const char*> (&v), 4); };
    const auto u16 = [&f] (uint16_t v) { f.write (reinterpret_cast<const char*> (&v), 2); };
    const uint32_t frames = rate * seconds, dataBytes = frames * 4;
    f.write ("RIFF", 4);
    u32 (36 + dataBytes);
    f.write ("WAVEfmt ", 8);
    u32 (16);
    u16 (1);
    u16 (2);
    u32 (rate);
    u32 (rate * 4);
    u16 (4);
    u16 (16);
    f.write ("data", 4);
    u32 (dataBytes);
    uint32_t seed = 1;
    for (uint32_t i = 0; i < frames; ++i)
    {
        const double t = double (i) / rate, beat = std::fmod (t, 0.5);
        seed = seed * 1664525u + 1013904223u;
        const double noise = 0.02 * (double (seed >> 8) / double (1u << 24) - 0.5);
        const double kick = 0.5 * std::sin (2 * M_PI * 60 * beat) * std::exp (-beat * 30);
        const double l = 0.2 * std::sin (2 * M_PI * 220 * t) + 0.1 * std::sin (2 * M_PI * 660 * t) + kick + noise;
        const double r = 0.2 * std::sin (2 * M_PI * 277 * t) + 0.1 * std::sin (2 * M_PI * 1108 * t) + kick - noise;
        u16 (uint16_t (int16_t (std::lround (l * 32767))));
        u16 (uint16_t (int16_t (std::lround (r * 32767))));
    }
    return path;
}

const std::string& testWav()
{
    static const std::string path = writeTestWav();
    return path;
}

void decodeResampleMel (benchmark::State& state)
{
    for (auto _ : state)
        benchmark::DoNotOptimize (ictus::melFromFile (testWav()));
}

void decodeOnly (benchmark::State& state)
{
    for (auto _ : state)
        benchmark::DoNotOptimize (ictus::decodeMono (testWav()));
}

void resampleOnly (benchmark::State& state)
{
    const auto mono = ictus::decodeMono (testWav());
    for (auto _ : state)
        benchmark::DoNotOptimize (ictus::resample (mono.samples, mono.sampleRate));
}

void melOnly (benchmark::State& state)
{
    const auto mono = ictus::decodeMono (testWav());
    const auto y = ictus::resample (mono.samples, mono.sampleRate);
    for (auto _ : state)
        benchmark::DoNotOptimize (ictus::melSpectrogram (y));
}

void streamingMel512 (benchmark::State& state)
{
    const auto mono = ictus::decodeMono (testWav());
    for (auto _ : state)
    {
        ictus::StreamingMelOptions options;
        options.inputRate = mono.sampleRate;
        ictus::StreamingMel mel (options);
        ictus::MelFrames out;
        for (std::size_t at = 0; at < mono.samples.size(); at += 512)
            mel.push (mono.samples.data() + at, std::min<std::size_t> (512, mono.samples.size() - at), out);
        mel.finish (out);
        benchmark::DoNotOptimize (out);
    }
}
} // namespace

BENCHMARK (decodeResampleMel)->Unit (benchmark::kMillisecond)->UseRealTime()->MinTime (2.0);
BENCHMARK (decodeOnly)->Unit (benchmark::kMillisecond)->UseRealTime();
BENCHMARK (resampleOnly)->Unit (benchmark::kMillisecond)->UseRealTime();
BENCHMARK (melOnly)->Unit (benchmark::kMillisecond)->UseRealTime();
BENCHMARK (streamingMel512)->Unit (benchmark::kMillisecond)->UseRealTime();

int main (int argc, char** argv)
{
    std::printf ("threads in use: %d; input: %d s of %d Hz 16-bit stereo WAV\n", ictus::setThreadCount (0), seconds,
                 rate);
    testWav();
    benchmark::Initialize (&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::filesystem::remove (testWav());
    return 0;
}
