#include "DataFixtures.h"
#include "TestSupport.h"
#include "ictus/Error.h"
#include "data/BatchLoader.h"

#include <torch/torch.h>

using namespace ictus;

namespace
{
/** Folders of 2..9 s (sum 44 s): windows of 2 s give 1+1+2+2+3+3+4+4 = 20 randomStart items per epoch. */
std::shared_ptr<const ConductorDataset> makeDataset (const std::string& name)
{
    const auto root = test::tempDir (name);
    test::writeSplit (root, "train", { 2, 3, 4, 5, 6, 7, 8, 9 });
    return std::make_shared<const ConductorDataset> (root, "train", BadFolderPolicy::fail);
}

LoaderOptions options (int workers, uint64_t seed = 5)
{
    LoaderOptions o;
    o.sampling = { 2.0, SamplingScheme::randomStart, true, seed };
    o.batchSize = 4;
    o.workers = workers;
    return o;
}

void expectSameBatch (const Batch& a, const Batch& b, const std::string& where)
{
    EXPECT_EQ (a.epoch, b.epoch) << where;
    EXPECT_EQ (a.index, b.index) << where;
    EXPECT_EQ (a.windows, b.windows) << where;
    EXPECT_TRUE (torch::equal (a.mel, b.mel)) << where;
    EXPECT_TRUE (torch::equal (a.motion, b.motion)) << where;
}
} // namespace

TEST (BatchLoader, BatchesHoldAlignedMelAndMotionFromTheSameSeconds)
{
    auto data = makeDataset ("bl-aligned");
    BatchLoader loader (data, options (2));
    EXPECT_EQ (loader.batchesPerEpoch(), 5);
    for (int n = 0; n < 6; ++n)
    {
        const auto b = loader.next();
        ASSERT_EQ (b.mel.sizes(), (std::vector<int64_t> { 4, 180, 128 }));
        ASSERT_EQ (b.motion.sizes(), (std::vector<int64_t> { 4, 60, 13, 2 }));
        ASSERT_EQ (b.mel.dtype(), torch::kFloat32);
        ASSERT_EQ (b.motion.dtype(), torch::kFloat32);
        auto mel = b.mel.accessor<float, 3>();
        auto motion = b.motion.accessor<float, 4>();
        for (int i = 0; i < 4; ++i)
        {
            const auto w = b.windows[std::size_t (i)];
            for (int t = 0; t < 60; t += 7)
            {
                // Motion row t is frame start + t of that clip; mel rows 3t..3t+2 are mel frames 3(start + t)...
                ASSERT_EQ (motion[i][t][9][0], test::motionValue (w.clip, w.start + t, 9, 0));
                for (int k = 0; k < 3; ++k)
                    ASSERT_EQ (mel[i][3 * t + k][64], test::melValue (w.clip, 3 * (w.start + t) + k, 64));
            }
        }
    }
}

TEST (BatchLoader, MotionOnlyBatchesCarryNoMelAndTheSameMotionAndOrder)
{
    auto data = makeDataset ("bl-motion-only");
    auto withMel = options (2), motionOnly = options (2);
    motionOnly.readMel = false;
    BatchLoader a (data, withMel), b (data, motionOnly);
    for (int n = 0; n < 7; ++n)
    {
        const auto full = a.next(), bare = b.next();
        EXPECT_FALSE (bare.mel.defined());
        EXPECT_EQ (bare.windows, full.windows);
        EXPECT_TRUE (torch::equal (bare.motion, full.motion));
    }
    EXPECT_EQ (b.position().fingerprint, a.position().fingerprint)
        << "a run may resume with or without cached features";
    std::vector<float> motion (60 * 26, -1.0f);
    data->readWindow (3, 7, 60, nullptr, motion.data());
    EXPECT_EQ (motion[26 * 5 + 9 * 2], test::motionValue (3, 12, 9, 0));
}

TEST (BatchLoader, OrderDependsOnlyOnSeedAndEpochNotOnThreads)
{
    auto data = makeDataset ("bl-determinism");
    auto o1 = options (1), o3 = options (3);
    o1.prefetch = 1;
    o3.prefetch = 7;
    BatchLoader one (data, o1), three (data, o3);
    for (int n = 0; n < 12; ++n) // two and a half epochs of 5 batches
        expectSameBatch (one.next(), three.next(), "batch " + std::to_string (n));
    BatchLoader otherSeed (data, options (2, 6));
    BatchLoader again (data, options (2, 5));
    EXPECT_NE (otherSeed.next().windows, again.next().windows);
}

TEST (BatchLoader, EpochsAdvanceAndReshuffle)
{
    auto data = makeDataset ("bl-epochs");
    auto o = options (2);
    o.sampling.scheme = SamplingScheme::allChunks; // 1+1+2+2+3+3+4+4 = 20 chunks of 2 s
    BatchLoader loader (data, o);
    ASSERT_EQ (loader.batchesPerEpoch(), 5);
    std::vector<WindowRef> first, second;
    for (int n = 0; n < 10; ++n)
    {
        const auto b = loader.next();
        EXPECT_EQ (b.epoch, n / 5);
        EXPECT_EQ (b.index, n % 5);
        auto& into = n < 5 ? first : second;
        into.insert (into.end(), b.windows.begin(), b.windows.end());
    }
    EXPECT_NE (first, second);
    auto key = [] (const WindowRef& w) { return std::make_pair (w.clip, w.start); };
    auto sorted = [&] (std::vector<WindowRef> v)
    {
        std::sort (v.begin(), v.end(), [&] (auto a, auto b) { return key (a) < key (b); });
        return v;
    };
    EXPECT_EQ (sorted (first), sorted (second)); // each epoch is every chunk once
}

TEST (BatchLoader, ResumedLoaderContinuesBitForBit)
{
    auto data = makeDataset ("bl-resume");
    BatchLoader reference (data, options (2));
    std::vector<Batch> expected;
    LoaderPosition saved;
    for (int n = 0; n < 11; ++n)
    {
        if (n == 7) // mid-epoch 1
            saved = reference.position();
        expected.push_back (reference.next());
    }
    EXPECT_EQ (saved.epoch, 1);
    EXPECT_EQ (saved.batch, 2);
    const auto text = saved.toString();
    BatchLoader resumed (data, options (3));
    resumed.next(); // whatever it had started on is discarded by seek
    resumed.seek (LoaderPosition::fromString (text));
    EXPECT_EQ (resumed.position(), saved);
    for (int n = 7; n < 11; ++n)
        expectSameBatch (resumed.next(), expected[std::size_t (n)], "resumed batch " + std::to_string (n));
}

TEST (BatchLoader, PositionTextRoundTripsAndRejectsGarbage)
{
    const LoaderPosition p { 18446744073709551615ull, 12, 3, 987654321 };
    EXPECT_EQ (LoaderPosition::fromString (p.toString()), p);
    for (const std::string bad : { "", "ictus-loader-v1", "ictus-loader-v2 seed=1 epoch=2 batch=3 fingerprint=4",
                                   "ictus-loader-v1 seed=1 epoch=x batch=3 fingerprint=4",
                                   "ictus-loader-v1 seed=1 epoch=2 batch=3 fingerprint=4 more" })
        EXPECT_THROW (LoaderPosition::fromString (bad), Error) << bad;
}

TEST (BatchLoader, SeekRejectsAPositionFromOtherSettings)
{
    auto data = makeDataset ("bl-seekbad");
    BatchLoader loader (data, options (1));
    auto o = options (1);
    o.batchSize = 3;
    BatchLoader other (data, o);
    EXPECT_THROW (loader.seek (other.position()), Error);
    BatchLoader otherSeed (data, options (1, 99));
    EXPECT_THROW (loader.seek (otherSeed.position()), Error);
    auto p = loader.position();
    p.batch = loader.batchesPerEpoch();
    EXPECT_THROW (loader.seek (p), Error);
}

TEST (BatchLoader, KeepingTheLastBatchGivesASmallerOne)
{
    auto data = makeDataset ("bl-droplast");
    auto o = options (2);
    o.dropLast = false;
    o.batchSize = 3;
    BatchLoader loader (data, o);
    ASSERT_EQ (loader.batchesPerEpoch(), 7); // 20 items: 6 x 3 + 2
    std::vector<int64_t> sizes;
    for (int n = 0; n < 8; ++n)
        sizes.push_back (loader.next().mel.size (0));
    EXPECT_EQ (sizes, (std::vector<int64_t> { 3, 3, 3, 3, 3, 3, 2, 3 }));
    o.dropLast = true;
    EXPECT_EQ (BatchLoader (data, o).batchesPerEpoch(), 6);
    auto big = options (1);
    big.batchSize = 21;
    EXPECT_THROW (BatchLoader (data, big), Error); // drop_last leaves nothing
}

TEST (BatchLoader, AFileBrokenAfterOpeningFailsThatBatchNamingTheFile)
{
    const auto root = test::tempDir ("bl-broken");
    test::writeSplit (root, "train", { 2, 2 });
    auto data = std::make_shared<const ConductorDataset> (root, "train", BadFolderPolicy::fail);
    std::filesystem::resize_file (root + "/train/1/mel.npy", 1000);
    auto o = options (1);
    o.batchSize = 2;
    o.sampling.shuffle = false;
    BatchLoader loader (data, o);
    try
    {
        loader.next();
        ADD_FAILURE() << "no error";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find (root + "/train/1/mel.npy"), std::string::npos) << e.what();
    }
}

TEST (BatchLoader, WaitStatisticsCountTheConsumersBatches)
{
    auto data = makeDataset ("bl-wait");
    BatchLoader loader (data, options (2));
    EXPECT_EQ (loader.waitStats().batches, 0);
    for (int n = 0; n < 5; ++n)
        loader.next();
    const auto s = loader.waitStats();
    EXPECT_EQ (s.batches, 5);
    EXPECT_GE (s.waitSeconds, 0.0);
    EXPECT_LE (s.waitSeconds, s.elapsedSeconds);
    EXPECT_GE (s.waitFraction(), 0.0);
    EXPECT_LE (s.waitFraction(), 1.0);
    loader.resetWaitStats();
    EXPECT_EQ (loader.waitStats().batches, 0);
}

TEST (BatchLoader, LoadWindowsReadsAnEvaluationList)
{
    auto data = makeDataset ("bl-list");
    const auto b = loadWindows (*data, { { 7, 0 }, { 7, 240 } }, 30);
    ASSERT_EQ (b.motion.sizes(), (std::vector<int64_t> { 2, 30, 13, 2 }));
    EXPECT_EQ (b.motion[1][0][0][0].item<float>(), test::motionValue (7, 240, 0, 0));
    EXPECT_EQ (b.mel[1][89][0].item<float>(), test::melValue (7, 720 + 89, 0));
}

TEST (BatchLoader, BatchesOutliveTheLoaderAndPooledBuffersAreReused)
{
    auto data = makeDataset ("bl-outlive");
    std::vector<Batch> kept;
    {
        BatchLoader loader (data, options (2));
        for (int n = 0; n < 3; ++n)
            kept.push_back (loader.next());
        for (int n = 0; n < 20; ++n) // buffers of dropped batches come back for new ones
        {
            const auto b = loader.next();
            ASSERT_EQ (b.motion[0][0][0][0].item<float>(),
                       test::motionValue (b.windows[0].clip, b.windows[0].start, 0, 0));
        }
    }
    const auto& w = kept[2].windows[3];
    EXPECT_EQ (kept[2].mel[3][5][7].item<float>(), test::melValue (w.clip, 3 * w.start + 5, 7));
}

TEST (BatchLoader, TwoShardsOfABatchAreItsHalvesWithTheSameKeysAndPositions)
{
    auto data = makeDataset ("bl-shards");
    auto whole = options (1);
    whole.batchSize = 4;
    BatchLoader one (data, whole);
    auto half = whole;
    half.batchSize = 2;
    half.shards = 2;
    std::vector<std::unique_ptr<BatchLoader>> shards;
    for (int s = 0; s < 2; ++s)
    {
        half.shard = s;
        shards.push_back (std::make_unique<BatchLoader> (data, half));
    }
    EXPECT_EQ (shards[0]->batchesPerEpoch(), one.batchesPerEpoch());
    EXPECT_EQ (shards[0]->fingerprint(), one.fingerprint()) << "the same global batch: a position resumes in either";
    for (int n = 0; n < 7; ++n) // into the second epoch
    {
        const auto b = one.next(), first = shards[0]->next(), second = shards[1]->next();
        ASSERT_EQ (b.keys.size(), 4u);
        EXPECT_EQ (std::vector<uint64_t> (b.keys.begin(), b.keys.begin() + 2), first.keys) << "batch " << n;
        EXPECT_EQ (std::vector<uint64_t> (b.keys.begin() + 2, b.keys.end()), second.keys) << "batch " << n;
        EXPECT_TRUE (torch::equal (b.motion, torch::cat ({ first.motion, second.motion }))) << "batch " << n;
        EXPECT_TRUE (torch::equal (b.mel, torch::cat ({ first.mel, second.mel }))) << "batch " << n;
        EXPECT_EQ (b.epoch, first.epoch);
    }
    EXPECT_EQ (shards[1]->position(), one.position());
    EXPECT_NE (one.fingerprintFor (8), one.fingerprint());
    EXPECT_THROW (
        {
            auto bad = half;
            bad.shard = 2;
            BatchLoader b (data, bad);
        },
        Error);
}

TEST (BatchLoader, ThePositionOfAnItemIsTheBatchHoldingItOrTheNextEpoch)
{
    auto data = makeDataset ("bl-item");
    BatchLoader loader (data, options (1)); // 20 items, batches of 4: 5 per epoch
    EXPECT_EQ (loader.positionOfItem (1, 0).batch, 0);
    EXPECT_EQ (loader.positionOfItem (1, 9).batch, 2);
    EXPECT_EQ (loader.positionOfItem (1, 20).epoch, 2);
    EXPECT_EQ (loader.positionOfItem (1, 20).batch, 0);
}
