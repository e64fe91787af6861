// generateDataset: ConductorMotion100-format folders from composed, rendered and conducted clips, in parallel.
#include "synth/Random.h"
#include "synth/SynthData.h"
#include "synth/Truth.h"

#include "audio/MelSpectrogram.h"
#include "audio/Resampler.h"
#include "core/AtomicFile.h"
#include "ictus/Error.h"
#include "core/Npy.h"
#include "core/Threads.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

namespace ictus::synth
{

std::array<int, 3> splitCounts (double hours)
{
    const int total = std::max (1, int (std::lround (hours * 60.0)));
    const int held = total >= 20 ? int (std::lround (total * 0.05)) : (total >= 3 ? 1 : 0);
    return { total - 2 * held, held, held };
}

uint64_t clipSeed (uint64_t seed, const std::string& split, int index)
{
    uint64_t h = mixSeed (seed);
    for (char c : split)
        h = mixSeed (h ^ uint64_t (uint8_t (c)));
    return mixSeed (h ^ (uint64_t (index) * 0x9E3779B97F4A7C15ull));
}

const std::vector<std::string>& knownSoundFonts()
{
    static const std::vector<std::string> paths { "/usr/share/sounds/sf2/FluidR3_GM.sf2",
                                                  "/usr/share/sounds/sf2/TimGM6mb.sf2",
                                                  "/usr/share/sounds/sf3/MuseScore_General_Full.sf3" };
    return paths;
}

std::vector<std::string> defaultSoundFonts()
{
    std::vector<std::string> present;
    for (const std::string& path : knownSoundFonts())
        if (std::filesystem::is_regular_file (path))
            present.push_back (path);
    return present;
}

const std::string& chooseSoundFont (uint64_t seed, const std::vector<std::string>& soundFonts)
{
    check (! soundFonts.empty(), "synth: no soundfont (install fluid-soundfont-gm or pass one)");
    Random rng (mixSeed (seed + 5));
    return soundFonts[std::size_t (rng.integer (0, int (soundFonts.size()) - 1))];
}

SynthClip generateClip (uint64_t seed, double seconds, int renderRate, const std::vector<std::string>& soundFonts)
{
    SynthClip clip;
    clip.score = composeScore (mixSeed (seed + 1), seconds);
    clip.chain = drawRenderChain (mixSeed (seed + 2));
    clip.style = drawConductorStyle (mixSeed (seed + 3));
    clip.soundFont = chooseSoundFont (seed, soundFonts);
    clip.audio = renderScore (clip.score, clip.chain, renderRate, clip.soundFont);
    std::vector<float> samples = resample (clip.audio.mono(), renderRate, layout::sampleRate);
    samples.resize (std::size_t (std::lround (seconds * layout::sampleRate)), 0.0f);
    clip.mel = melSpectrogram (samples);
    clip.motion = conductScore (clip.score, clip.style, mixSeed (seed + 4));
    return clip;
}

void writeClip (const SynthClip& clip, const std::string& folder, bool keepAudio)
{
    std::filesystem::create_directories (folder);
    writeNpy (folder + "/mel.npy", clip.mel.values.data(), { clip.mel.frames, layout::melBins });
    writeNpy (folder + "/motion.npy", clip.motion.xy.data(), { clip.motion.frames, layout::joints, layout::coords });
    const std::string text = truthJson (clip.score, clip.chain, clip.style, clip.soundFont).dump (1);
    writeTextAtomically (folder + "/truth.json", text + "\n");
    if (keepAudio)
        writeWav (folder + "/audio.wav", clip.audio);
}

namespace
{

struct Job
{
    std::string split;
    int index;
};

void checkOptions (const SynthOptions& o)
{
    check (! o.outDir.empty(), "synth-data: the output folder is empty");
    check (o.hours > 0 && o.hours <= 10000, "synth-data: hours must be in (0, 10000], got " + std::to_string (o.hours));
    check (o.threads >= 0, "synth-data: threads must be >= 0");
    check (o.renderRate >= 22050 && o.renderRate <= 96000, "synth-data: render rate must be 22050..96000 Hz");
    check (! o.soundFonts.empty(), "synth-data: no soundfont (apt install fluid-soundfont-gm, or pass --soundfont)");
    for (const std::string& path : o.soundFonts)
        if (! std::filesystem::exists (path))
            throw Error (path, "soundfont not found", "a General MIDI .sf2 or .sf3 (apt install fluid-soundfont-gm)",
                         "no such file");
}

std::vector<Job> listJobs (const std::array<int, 3>& counts)
{
    static const char* splits[] = { "train", "val", "test" };
    std::vector<Job> jobs;
    for (int s = 0; s < 3; ++s)
        for (int k = 0; k < counts[std::size_t (s)]; ++k)
            jobs.push_back ({ splits[s], k });
    return jobs;
}

void writeManifest (const SynthOptions& o, const std::array<int, 3>& counts)
{
    const nlohmann::json manifest { { "generator", "ictus synth" }, { "seed", o.seed },
                                    { "hours", o.hours },           { "train", counts[0] },
                                    { "val", counts[1] },           { "test", counts[2] },
                                    { "renderRate", o.renderRate }, { "soundFonts", o.soundFonts } };
    writeTextAtomically (o.outDir + "/synth.json", manifest.dump (1) + "\n");
}

} // namespace

SynthSummary generateDataset (const SynthOptions& options)
{
    checkOptions (options);
    const auto start = std::chrono::steady_clock::now();
    const std::array<int, 3> counts = splitCounts (options.hours);
    const std::vector<Job> jobs = listJobs (counts);
    std::filesystem::create_directories (options.outDir);
    writeManifest (options, counts);

    std::atomic<std::size_t> next { 0 };
    std::atomic<bool> failed { false };
    std::mutex mutex;
    std::exception_ptr error;
    int done = 0;
    auto work = [&]
    {
        for (std::size_t i; ! failed && (i = next++) < jobs.size();)
            try
            {
                const Job& job = jobs[i];
                const std::string name = job.split + "/" + std::to_string (job.index);
                const SynthClip clip = generateClip (clipSeed (options.seed, job.split, job.index), 60.0,
                                                     options.renderRate, options.soundFonts);
                writeClip (clip, options.outDir + "/" + name, options.keepAudio);
                std::lock_guard<std::mutex> lock (mutex);
                const double elapsed = std::chrono::duration<double> (std::chrono::steady_clock::now() - start).count();
                if (options.progress)
                    options.progress ({ ++done, int (jobs.size()), name, elapsed });
            }
            catch (...)
            {
                std::lock_guard<std::mutex> lock (mutex);
                if (! error)
                    error = std::current_exception();
                failed = true;
            }
    };
    const int threads = std::clamp (options.threads > 0 ? options.threads : hardwareThreads(), 1, int (jobs.size()));
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back (work);
    for (auto& t : pool)
        t.join();
    if (error)
        std::rethrow_exception (error);
    return { counts[0], counts[1], counts[2],
             std::chrono::duration<double> (std::chrono::steady_clock::now() - start).count() };
}

} // namespace ictus::synth
