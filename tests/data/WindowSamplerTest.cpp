#include "DataFixtures.h"
#include "TestSupport.h"
#include "ictus/Error.h"
#include "data/WindowSampler.h"

#include <algorithm>
#include <set>

using namespace ictus;

namespace
{
/** Clips of 60, 45, 10 and 31 s (folders 0..3). */
ConductorDataset makeDataset (const std::string& name)
{
    const auto root = test::tempDir (name);
    test::writeSplit (root, "train", { 60, 45, 10, 31 });
    return ConductorDataset (root, "train", BadFolderPolicy::fail);
}

std::vector<WindowRef> epoch (const WindowSampler& s, int64_t e)
{
    return s.items (e, 0, s.itemsPerEpoch());
}
} // namespace

TEST (WindowSampler, AllChunksListsEveryWholeChunkInFolderOrder)
{
    const auto d = makeDataset ("ws-chunks");
    WindowSampler s (d, { 30.0, SamplingScheme::allChunks, false, 1 });
    EXPECT_EQ (s.windowFrames(), 900);
    EXPECT_EQ (s.clipsTooShort(), 1); // the 10 s clip
    const std::vector<WindowRef> expected { { 0, 0 }, { 0, 900 }, { 1, 0 }, { 3, 0 } };
    EXPECT_EQ (epoch (s, 0), expected);
    EXPECT_EQ (epoch (s, 5), expected); // the reference's fixed list, every epoch
}

TEST (WindowSampler, RandomChunkGivesOneWholeChunkPerFolder)
{
    const auto d = makeDataset ("ws-randchunk");
    WindowSampler s (d, { 30.0, SamplingScheme::randomChunk, false, 3 });
    ASSERT_EQ (s.itemsPerEpoch(), 3); // __len__ = folders (that hold a chunk)
    std::set<int> firstClipStarts;
    for (int e = 0; e < 40; ++e)
    {
        const auto items = epoch (s, e);
        EXPECT_EQ (items[0].clip, 0);
        EXPECT_EQ (items[1].clip, 1);
        EXPECT_EQ (items[1].start, 0); // 45 s: one chunk
        EXPECT_EQ (items[2].clip, 3);
        EXPECT_TRUE (items[0].start == 0 || items[0].start == 900);
        firstClipStarts.insert (items[0].start);
    }
    EXPECT_EQ (firstClipStarts.size(), 2u); // both chunks of the 60 s clip turn up
}

TEST (WindowSampler, RandomStartUsesAnyMotionFrameOfTheClip)
{
    const auto d = makeDataset ("ws-randstart");
    WindowSampler s (d, { 10.0, SamplingScheme::randomStart, true, 9 });
    EXPECT_EQ (s.windowFrames(), 300);
    EXPECT_EQ (s.itemsPerEpoch(), 6 + 4 + 1 + 3); // floor(seconds / 10) per clip
    EXPECT_EQ (s.clipsTooShort(), 0);
    const int lengths[] = { 1800, 1350, 300, 930 };
    std::set<int> starts;
    bool offGrid = false;
    for (int e = 0; e < 20; ++e)
        for (auto w : epoch (s, e))
        {
            ASSERT_GE (w.start, 0);
            ASSERT_LE (w.start + 300, lengths[w.clip]);
            if (w.clip == 0)
                starts.insert (w.start);
            offGrid = offGrid || w.start % 30 != 0;
        }
    EXPECT_GT (starts.size(), 50u);
    EXPECT_TRUE (offGrid); // not limited to whole seconds
}

TEST (WindowSampler, ShuffleIsAPermutationFixedBySeedAndEpoch)
{
    const auto d = makeDataset ("ws-shuffle");
    WindowSampler plain (d, { 5.0, SamplingScheme::allChunks, false, 7 });
    WindowSampler a (d, { 5.0, SamplingScheme::allChunks, true, 7 });
    WindowSampler b (d, { 5.0, SamplingScheme::allChunks, true, 7 });
    WindowSampler c (d, { 5.0, SamplingScheme::allChunks, true, 8 });
    auto sorted = [] (std::vector<WindowRef> v)
    {
        std::sort (v.begin(), v.end(),
                   [] (auto x, auto y) { return std::make_pair (x.clip, x.start) < std::make_pair (y.clip, y.start); });
        return v;
    };
    EXPECT_EQ (sorted (epoch (a, 0)), epoch (plain, 0));
    EXPECT_EQ (epoch (a, 0), epoch (b, 0));
    EXPECT_EQ (epoch (a, 3), epoch (b, 3));
    EXPECT_NE (epoch (a, 0), epoch (a, 1));
    EXPECT_NE (epoch (a, 0), epoch (c, 0));
    EXPECT_NE (epoch (a, 0), epoch (plain, 0));
    EXPECT_EQ (a.item (2, 5), epoch (a, 2)[5]);
}

TEST (WindowSampler, RejectsWindowsThatAreNotWholeFramesOrTooLong)
{
    const auto d = makeDataset ("ws-bad");
    EXPECT_THROW (WindowSampler (d, { 0.01, SamplingScheme::allChunks, false, 0 }), Error);
    EXPECT_THROW (WindowSampler (d, { -1.0, SamplingScheme::allChunks, false, 0 }), Error);
    EXPECT_THROW (WindowSampler (d, { 61.0, SamplingScheme::randomStart, false, 0 }), Error);
    EXPECT_EQ (WindowSampler (d, { 0.5, SamplingScheme::allChunks, false, 0 }).windowFrames(), 15);
}

TEST (WindowSampler, BoundedHashIsUniformEnough)
{
    std::vector<int> counts (7, 0);
    for (uint64_t i = 0; i < 70000; ++i)
        ++counts[std::size_t (boundedFromHash (counterHash (1, 2, i), 7))];
    for (int c : counts)
        EXPECT_NEAR (c, 10000, 500); // ~5 sigma of a binomial(70000, 1/7)
}
