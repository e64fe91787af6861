#include "synth/Render.h"
#include "synth/SynthData.h"

#include "TestSupport.h"
#include "audio/MelSpectrogram.h"
#include "core/Error.h"
#include "core/Npy.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

using namespace ictus;
using namespace ictus::synth;

namespace
{

std::string readBytes (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    return { std::istreambuf_iterator<char> (in), std::istreambuf_iterator<char>() };
}

double rms (const std::vector<float>& x, std::size_t from, std::size_t to)
{
    double s = 0;
    for (std::size_t i = from; i < to; ++i)
        s += double (x[i]) * x[i];
    return std::sqrt (s / double (std::max<std::size_t> (1, to - from)));
}

} // namespace

TEST (SynthData, SplitCountsFollowConductorMotion100Proportions)
{
    EXPECT_EQ (splitCounts (10.0), (std::array<int, 3> { 540, 30, 30 }));
    EXPECT_EQ (splitCounts (0.05), (std::array<int, 3> { 1, 1, 1 }));
    EXPECT_EQ (splitCounts (1.0 / 60), (std::array<int, 3> { 1, 0, 0 }));
}

TEST (SynthRender, RendersAudibleMusicOfTheExactLengthAndSilenceBeforeTheEntry)
{
    for (uint64_t seed = 0; seed < 40; ++seed)
    {
        const Score score = composeScore (seed, 8.0);
        if (score.pauses.empty() || score.pauses.front().start > 0 || score.pauses.front().end < 1.5)
            continue; // look for a clip that starts with silence
        RenderChain chain;
        const StereoAudio audio = renderScore (score, chain, 22050);
        ASSERT_EQ (audio.left.size(), std::size_t (8 * 22050));
        const double quiet = rms (audio.left, 0, std::size_t (0.9 * 22050));
        const std::size_t entry = std::size_t (score.pauses.front().end * 22050);
        const double loud = rms (audio.left, entry, std::min (audio.left.size(), entry + 22050));
        EXPECT_GT (loud, 1e-3);
        EXPECT_LT (quiet, loud * 1e-3) << "silence before the first entry (no noise in a default chain)";
        return;
    }
    FAIL() << "no clip starting with silence in 40 seeds";
}

TEST (SynthData, WritesConductorMotion100LayoutWithTruth)
{
    const std::string dir = test::tempDir ("synth_layout");
    SynthOptions options;
    options.outDir = dir;
    options.hours = 0.05; // 3 folders: train/0, val/0, test/0
    options.seed = 5;
    options.keepAudio = true;
    int calls = 0;
    options.progress = [&] (const SynthProgress& p) { ++calls; EXPECT_EQ (p.total, 3); };
    const SynthSummary summary = generateDataset (options);
    EXPECT_EQ (calls, 3);
    EXPECT_EQ (summary.train + summary.val + summary.test, 3);
    for (const char* split : { "train", "val", "test" })
    {
        const std::string folder = dir + "/" + split + "/0";
        const NpyArray mel = readNpy (folder + "/mel.npy");
        const NpyArray motion = readNpy (folder + "/motion.npy");
        EXPECT_EQ (mel.shape(), (std::vector<int64_t> { 5400, 128 }));
        EXPECT_EQ (motion.shape(), (std::vector<int64_t> { 1800, 13, 2 }));
        EXPECT_EQ (mel.type(), NpyType::float32);
        for (float v : mel.toFloats())
            ASSERT_TRUE (v >= 0.0f && v <= 1.0f);
        const auto truth = nlohmann::json::parse (std::ifstream (folder + "/truth.json"));
        EXPECT_GT (truth["beats"].size(), 20u);
        EXPECT_GT (truth["downbeats"].size(), 3u);
        EXPECT_FALSE (truth["meter"].empty());
        EXPECT_FALSE (truth["tempo"].empty());
        EXPECT_FALSE (truth["dynamics"].empty());
        EXPECT_TRUE (std::filesystem::exists (folder + "/audio.wav"));
    }
}

TEST (SynthData, MelIsTheAudioPipelinesMelOfTheRenderedAudio)
{
    // The kept audio.wav decoded by engine/audio's melFromFile gives (up to 16-bit rounding) the stored mel.
    const std::string dir = test::tempDir ("synth_mel");
    const SynthClip clip = generateClip (clipSeed (9, "train", 0), 10.0);
    writeClip (clip, dir, true);
    const MelFrames decoded = melFromFile (dir + "/audio.wav");
    ASSERT_EQ (decoded.frames, clip.mel.frames);
    double diff = 0;
    for (std::size_t i = 0; i < decoded.values.size(); ++i)
        diff += std::abs (decoded.values[i] - clip.mel.values[i]);
    EXPECT_LT (diff / double (decoded.values.size()), 0.02);
}

TEST (SynthData, SameSeedSameFilesWhateverTheThreadCount)
{
    const std::string a = test::tempDir ("synth_t1"), b = test::tempDir ("synth_t2"), c = test::tempDir ("synth_seed");
    SynthOptions options;
    options.hours = 2.0 / 60.0; // two train folders
    options.seed = 77;
    options.outDir = a;
    options.threads = 1;
    generateDataset (options);
    options.outDir = b;
    options.threads = 2;
    generateDataset (options);
    options.outDir = c;
    options.seed = 78;
    generateDataset (options);
    for (const char* k : { "0", "1" })
        for (const char* file : { "mel.npy", "motion.npy", "truth.json" })
        {
            const std::string rel = std::string ("/train/") + k + "/" + file;
            EXPECT_EQ (readBytes (a + rel), readBytes (b + rel)) << rel;
            EXPECT_NE (readBytes (a + rel), readBytes (c + rel)) << rel;
        }
}

TEST (SynthData, BadOptionsGetClearErrors)
{
    SynthOptions options;
    EXPECT_THROW (generateDataset (options), Error); // no folder
    options.outDir = test::tempDir ("synth_bad");
    options.soundFont = "/nonexistent.sf2";
    try
    {
        generateDataset (options);
        FAIL();
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find ("nonexistent.sf2"), std::string::npos);
    }
}
