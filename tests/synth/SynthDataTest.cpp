#include "synth/Random.h"
#include "synth/Render.h"
#include "synth/SynthData.h"
#include "synth/Truth.h"

#include "TestSupport.h"
#include "audio/MelSpectrogram.h"
#include "ictus/Error.h"
#include "core/Npy.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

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
    options.progress = [&] (const SynthProgress& p)
    {
        ++calls;
        EXPECT_EQ (p.total, 3);
    };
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
        const std::string font = truth["render"]["soundFont"];
        EXPECT_NE (std::find (options.soundFonts.begin(), options.soundFonts.end(), font), options.soundFonts.end())
            << font;
        EXPECT_TRUE (truth["render"].contains ("room") && truth["render"].contains ("mastering"));
    }
    const auto manifest = nlohmann::json::parse (std::ifstream (dir + "/synth.json"));
    EXPECT_EQ (manifest["soundFonts"].get<std::vector<std::string>>(), options.soundFonts);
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
    options.soundFonts = { "/nonexistent.sf2" };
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

TEST (SynthEnsemble, OffsetsHaveTheDrawnSpreadAndZeroMean)
{
    int timed = 0, tight = 0;
    double lo = 1e9, hi = 0;
    for (uint64_t seed = 0; seed < 60; ++seed)
    {
        const Score score = composeScore (seed, 4.0);
        const RenderChain chain = drawRenderChain (mixSeed (seed + 2));
        const std::vector<double> offsets = ensembleOffsets (score, chain);
        ASSERT_EQ (offsets.size(), score.instruments.size());
        double mean = 0, square = 0;
        for (double o : offsets)
            mean += o / double (offsets.size());
        for (double o : offsets)
            square += (o - mean) * (o - mean) / double (offsets.size());
        EXPECT_NEAR (mean, 0.0, 1e-12) << "the ensemble's mean stays on the beat";
        EXPECT_NEAR (1000 * std::sqrt (square), chain.ensembleSpreadMs, 1e-9);
        if (chain.ensembleSpreadMs > 0)
            ++timed, lo = std::min (lo, chain.ensembleSpreadMs), hi = std::max (hi, chain.ensembleSpreadMs);
        else
            ++tight;
    }
    EXPECT_GT (timed, 45);
    EXPECT_GT (tight, 0);
    EXPECT_GE (lo, 10.0);
    EXPECT_LE (hi, 40.0);
    EXPECT_GT (hi - lo, 15.0);
}

TEST (SynthEnsemble, NotesMoveByTheirChannelsOffsetAndTheTruthBeatsStayTheScores)
{
    for (uint64_t seed = 0; seed < 6; ++seed)
    {
        const Score score = composeScore (seed, 30.0);
        RenderChain chain = drawRenderChain (mixSeed (seed + 2));
        chain.ensembleSpreadMs = 25, chain.noteJitterMs = 4;
        const std::vector<double> offsets = ensembleOffsets (score, chain);
        const std::vector<Note> played = performedNotes (score, chain);
        ASSERT_EQ (played.size(), score.notes.size());
        double sum = 0, square = 0;
        int n = 0;
        for (std::size_t i = 0; i < played.size(); ++i)
        {
            double offset = 0;
            for (std::size_t k = 0; k < score.instruments.size(); ++k)
                if (score.instruments[k].channel == played[i].channel)
                    offset = offsets[k];
            const double jitter = played[i].start - score.notes[i].start - offset;
            sum += jitter, square += jitter * jitter, ++n;
            EXPECT_GE (played[i].end - played[i].start, 0.03 - 1e-12);
            EXPECT_EQ (played[i].key, score.notes[i].key);
        }
        EXPECT_NEAR (sum / n, 0.0, 0.001);
        EXPECT_NEAR (1000 * std::sqrt (square / n), chain.noteJitterMs, 0.5) << "seed " << seed;
        // the truth is the score's: the same beats with or without the ensemble's timing, exactly
        const auto truth = truthJson (score, chain, drawConductorStyle (seed));
        const auto strict = truthJson (score, RenderChain {}, drawConductorStyle (seed));
        EXPECT_EQ (truth["beats"], strict["beats"]);
        EXPECT_EQ (truth["downbeats"], strict["downbeats"]);
        EXPECT_EQ (truth["meter"], strict["meter"]);
        EXPECT_EQ (truth["beats"].get<std::vector<double>>(), trueBeats (score));
        ASSERT_EQ (truth["instruments"].size(), offsets.size());
        for (std::size_t k = 0; k < offsets.size(); ++k)
            EXPECT_DOUBLE_EQ (truth["instruments"][k]["timingOffsetMs"].get<double>(), 1000 * offsets[k]);
    }
}

TEST (SynthData, SoundFontIsDrawnPerClipAndTheSameForTheSameSeed)
{
    const std::vector<std::string> list { "a.sf2", "b.sf2", "c.sf3" };
    std::set<std::string> seen;
    for (int k = 0; k < 30; ++k)
    {
        const uint64_t seed = clipSeed (1, "train", k);
        seen.insert (chooseSoundFont (seed, list));
        EXPECT_EQ (chooseSoundFont (seed, list), chooseSoundFont (seed, list));
        EXPECT_EQ (chooseSoundFont (seed, { "only.sf2" }), "only.sf2");
    }
    EXPECT_EQ (seen.size(), list.size());
    EXPECT_THROW (chooseSoundFont (1, {}), Error);
    for (const std::string& path : defaultSoundFonts())
        EXPECT_TRUE (std::filesystem::is_regular_file (path)) << path;
}

TEST (SynthRender, AudioStaysFiniteAndWithinFullScaleThroughRoomsAndMastering)
{
    int rooms = 0, loudness = 0, limited = 0, lossy = 0;
    for (uint64_t seed = 0; seed < 8; ++seed)
    {
        const Score score = composeScore (mixSeed (seed + 1), 8.0);
        const RenderChain chain = drawRenderChain (mixSeed (seed + 2));
        rooms += chain.room.dry() ? 0 : 1;
        lossy += chain.codec != LossyCodec::none ? 1 : 0;
        loudness += chain.mastering.loudness ? 1 : 0;
        limited += chain.mastering.limiter.active ? 1 : 0;
        const StereoAudio audio = renderScore (score, chain, 22050);
        ASSERT_EQ (audio.left.size(), std::size_t (8 * 22050));
        float peak = 0;
        for (const auto* ch : { &audio.left, &audio.right })
            for (float v : *ch)
            {
                ASSERT_TRUE (std::isfinite (v)) << "seed " << seed;
                ASSERT_LE (std::fabs (v), 1.0f) << "seed " << seed;
                peak = std::max (peak, std::fabs (v));
            }
        EXPECT_GT (peak, 1e-3f) << "seed " << seed;
        const bool limitedToCeiling = chain.mastering.loudness && chain.mastering.limiter.active;
        EXPECT_TRUE (! limitedToCeiling || peak <= float (std::pow (10.0, chain.mastering.limiter.ceilingDb / 20)))
            << "seed " << seed;
    }
    EXPECT_GT (rooms, 0);
    EXPECT_GT (loudness, 0);
    EXPECT_GT (limited, 0);
    EXPECT_GT (lossy, 0);
}
