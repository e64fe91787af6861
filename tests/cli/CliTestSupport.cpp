#include "CliTestSupport.h"
#include "core/Npy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace ictus::test
{

namespace
{
std::string slurp (const std::string& path)
{
    std::ifstream in (path);
    return std::string ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char>());
}

/** truth.json as synth-data writes it, its beats and bars only: a beat at every phase 0, four to the bar. */
void writeTruth (const std::string& folder, int seconds, double bpm)
{
    std::string beats, downbeats;
    for (int k = 0; k * 60.0 / bpm < seconds; ++k)
    {
        const auto t = std::to_string (k * 60.0 / bpm);
        beats += (k ? ", " : "") + t;
        if (k % 4 == 0)
            downbeats += (k ? ", " : "") + t;
    }
    std::ofstream (folder + "/truth.json") << "{\"beats\": [" << beats << "], \"downbeats\": [" << downbeats
                                           << "], \"meter\": [{\"start\": 0, \"conductedBeatsPerBar\": 4}]}\n";
}

/** A conductor-like clip: the right wrist swings down on each beat, the mel has an onset on each beat. */
void writeClip (const std::string& folder, int seconds, double bpm, std::mt19937& rng, bool truth)
{
    fs::create_directories (folder);
    const int frames = seconds * 30;
    std::vector<float> motion (std::size_t (frames) * 26), mel (std::size_t (frames) * 3 * 128);
    const float rest[26] = { .5f,  .4f,  .51f, .39f, .49f, .39f, .52f, .4f,  .48f, .4f,  .6f,  .48f, .4f,
                             .48f, .63f, .6f,  .37f, .6f,  .62f, .7f,  .38f, .7f,  .56f, .75f, .44f, .75f };
    std::normal_distribution<float> jitter (0.f, 0.002f);
    for (int f = 0; f < frames; ++f)
    {
        const double phase = std::fmod (f / 30.0 * bpm / 60.0, 1.0);
        for (int i = 0; i < 26; ++i)
            motion[std::size_t (f) * 26 + std::size_t (i)] = rest[i] + jitter (rng);
        motion[std::size_t (f) * 26 + 21] += float (0.08 * std::cos (2 * M_PI * phase)); // right wrist y
        motion[std::size_t (f) * 26 + 20] += float (0.03 * std::sin (2 * M_PI * phase));
    }
    for (int t = 0; t < frames * 3; ++t)
    {
        const double phase = std::fmod (t / 90.0 * bpm / 60.0, 1.0);
        for (int b = 0; b < 128; ++b)
            mel[std::size_t (t) * 128 + std::size_t (b)] = float (0.2 + 0.6 * std::exp (-phase * 12.0) * (b % 7) / 7.0);
    }
    writeNpy (folder + "/mel.npy", mel.data(), { frames * 3, 128 });
    writeNpy (folder + "/motion.npy", motion.data(), { frames, 13, 2 });
    if (truth)
        writeTruth (folder, seconds, bpm);
}
} // namespace

void expectCleanError (const CommandResult& r, const std::string& mention)
{
    EXPECT_NE (r.exitCode, 0);
    EXPECT_EQ (r.err.rfind ("error: ", 0), 0u) << r.err;
    EXPECT_NE (r.err.find (mention), std::string::npos) << r.err;
    EXPECT_LE (std::count (r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

CommandResult runIctus (const std::string& arguments)
{
    return runIctusWith ("", arguments);
}

CommandResult runIctusWith (const std::string& environment, const std::string& arguments)
{
    const auto dir = fs::temp_directory_path() / ("ictus-cli-" + std::to_string (std::random_device {}()));
    fs::create_directories (dir);
    const auto out = (dir / "out").string(), err = (dir / "err").string();
    const auto command =
        environment + " " + std::string (ICTUS_EXECUTABLE) + " " + arguments + " >" + out + " 2>" + err + " </dev/null";
    const int status = std::system (command.c_str());
    CommandResult r { WIFEXITED (status) ? WEXITSTATUS (status) : -1, slurp (out), slurp (err) };
    fs::remove_all (dir);
    return r;
}

void writeTinyDataset (const std::string& root, int train, int val, int test, int seconds, bool truth)
{
    std::mt19937 rng (7);
    const std::array<std::pair<const char*, int>, 3> splits {
        { { "train", train }, { "val", val }, { "test", test } }
    };
    for (const auto& [split, count] : splits)
        for (int k = 0; k < count; ++k)
            writeClip (root + "/" + split + "/" + std::to_string (k), seconds, 80.0 + 10.0 * k, rng, truth);
}

void writeClickWav (const std::string& path, double seconds, double bpm, int rate)
{
    const auto n = std::size_t (seconds * rate);
    std::vector<int16_t> pcm (n, 0);
    const auto period = std::size_t (rate * 60.0 / bpm);
    for (std::size_t s = 0; s < n; ++s)
        if (s % period < 400)
            pcm[s] = int16_t (12000 * std::sin (2 * M_PI * 1000.0 * double (s) / rate)
                              * (1.0 - double (s % period) / 400.0));
    std::ofstream out (path, std::ios::binary);
    auto put32 = [&] (uint32_t v) { out.write (reinterpret_cast<const char*> (&v), 4); };
    auto put16 = [&] (uint16_t v) { out.write (reinterpret_cast<const char*> (&v), 2); };
    out << "RIFF";
    put32 (uint32_t (36 + n * 2));
    out << "WAVEfmt ";
    put32 (16), put16 (1), put16 (1), put32 (uint32_t (rate)), put32 (uint32_t (rate * 2)), put16 (2), put16 (16);
    out << "data";
    put32 (uint32_t (n * 2));
    out.write (reinterpret_cast<const char*> (pcm.data()), std::streamsize (n * 2));
}

} // namespace ictus::test
