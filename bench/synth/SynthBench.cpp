// Throughput of the synthetic data generator: one 60-s folder end to end, and each stage.
#include "synth/Codec.h"
#include "synth/Random.h"
#include "synth/SynthData.h"

#include "audio/MelSpectrogram.h"
#include "audio/Resampler.h"

#include <benchmark/benchmark.h>

#include <filesystem>

using namespace ictus;
using namespace ictus::synth;

namespace
{

void folder (benchmark::State& state)
{
    const std::string dir = (std::filesystem::temp_directory_path() / "ictus_bench_synth").string();
    uint64_t seed = 0;
    for (auto _ : state)
        writeClip (generateClip (clipSeed (1, "train", int (seed++))), dir, false);
    std::filesystem::remove_all (dir);
}

/** generateDataset on every core: 10 folders (10 minutes of data); reports the projection for 10 hours. */
void dataset (benchmark::State& state)
{
    const std::string dir = (std::filesystem::temp_directory_path() / "ictus_bench_synth_set").string();
    double seconds = 0;
    for (auto _ : state)
    {
        SynthOptions options;
        options.outDir = dir;
        options.hours = 10.0 / 60.0;
        options.seed = 3;
        seconds += generateDataset (options).seconds;
        std::filesystem::remove_all (dir);
    }
    const double perFolder = seconds / double (state.iterations()) / 10.0;
    state.counters["wall_s_per_folder"] = perFolder;
    state.counters["projected_10h_minutes"] = perFolder * 600.0 / 60.0;
}

void compose (benchmark::State& state)
{
    uint64_t seed = 0;
    for (auto _ : state)
        benchmark::DoNotOptimize (composeScore (seed++));
}

void render (benchmark::State& state)
{
    uint64_t seed = 0;
    for (auto _ : state)
    {
        const Score score = composeScore (seed);
        benchmark::DoNotOptimize (renderScore (score, drawRenderChain (seed++), int (state.range (0))));
    }
}

void mel (benchmark::State& state)
{
    const StereoAudio audio = renderScore (composeScore (3), drawRenderChain (3), 44100);
    for (auto _ : state)
        benchmark::DoNotOptimize (melSpectrogram (resample (audio.mono(), 44100, 22050)));
}

void conduct (benchmark::State& state)
{
    uint64_t seed = 0;
    for (auto _ : state)
    {
        const Score score = composeScore (seed);
        benchmark::DoNotOptimize (conductScore (score, drawConductorStyle (seed), seed));
        ++seed;
    }
}

/** 61 s of stereo noise, as a render before the clip is cut from it. */
StereoAudio noise (int rate)
{
    Random rng (5);
    StereoAudio a;
    a.sampleRate = rate;
    for (int i = 0; i < 61 * rate; ++i)
        a.left.push_back (float (0.1 * rng.normal())), a.right.push_back (float (0.1 * rng.normal()));
    return a;
}

/** The room's convolution of 61 s at 44.1 kHz in the longest hall of the first 40 rooms drawn. */
void room (benchmark::State& state)
{
    Room hall;
    for (uint64_t seed = 0; seed < 40; ++seed)
        if (const Room r = drawRoom (mixSeed (seed)); r.rt60[0] > hall.rt60[0])
            hall = r;
    const StereoAudio input = noise (44100);
    for (auto _ : state)
    {
        StereoAudio a = input;
        applyRoom (a.left, a.right, hall, a.sampleRate);
        benchmark::DoNotOptimize (a.left.data());
    }
    state.counters["rt60_low_s"] = hall.rt60[0];
}

/** The mastering of 60 s at 44.1 kHz with compressor, limiter and a loudness target (the limiter's refinement). */
void mastering (benchmark::State& state)
{
    Mastering m;
    m.compressor.active = true, m.compressor.ratio = 3;
    m.limiter.active = true;
    m.loudness = true, m.loudnessLufs = -14;
    const StereoAudio input = noise (44100);
    for (auto _ : state)
    {
        StereoAudio a = input;
        benchmark::DoNotOptimize (master (a, m));
    }
}

/** The lossy round trip of 60 s at 44.1 kHz (0 = MP3, 1 = AAC) at 128 kbit/s. */
void codec (benchmark::State& state)
{
    const StereoAudio input = noise (44100);
    for (auto _ : state)
    {
        StereoAudio a = input;
        lossyRoundTrip (a, state.range (0) == 0 ? LossyCodec::mp3 : LossyCodec::aac, 128);
        benchmark::DoNotOptimize (a.left.data());
    }
}

} // namespace

BENCHMARK (codec)->Arg (0)->Arg (1)->Unit (benchmark::kMillisecond)->Iterations (2);
BENCHMARK (room)->Unit (benchmark::kMillisecond)->Iterations (3);
BENCHMARK (mastering)->Unit (benchmark::kMillisecond)->Iterations (3);
BENCHMARK (folder)->Unit (benchmark::kSecond)->Iterations (4);
BENCHMARK (dataset)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime();
BENCHMARK (compose)->Unit (benchmark::kMillisecond);
BENCHMARK (render)->Arg (44100)->Arg (22050)->Unit (benchmark::kSecond)->Iterations (3);
BENCHMARK (mel)->Unit (benchmark::kSecond)->Iterations (3);
BENCHMARK (conduct)->Unit (benchmark::kMillisecond)->Iterations (10);

BENCHMARK_MAIN();
