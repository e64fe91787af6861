#include "DataFixtures.h"
#include "TestSupport.h"
#include "ictus/Error.h"
#include "data/Dataset.h"

#include <fstream>

using namespace ictus;
namespace fs = std::filesystem;

namespace
{
/** Runs open with both policies on a split holding one good clip and the given bad folder "1". */
struct BadCase
{
    std::string name;
    std::string badFile; ///< which file the message must name (mel.npy or motion.npy)
    void (*spoil) (const std::string& folder);
};

void writeText (const std::string& path, const std::string& text)
{
    std::ofstream (path, std::ios::binary) << text;
}

void truncateFile (const std::string& path, std::uintmax_t keep)
{
    fs::resize_file (path, keep);
}

std::vector<float> zeros (std::size_t n)
{
    return std::vector<float> (n, 0.0f);
}

const std::vector<BadCase>& badCases()
{
    static const std::vector<BadCase> cases {
        { "missing mel", "mel.npy", [] (const std::string& f) { fs::remove (f + "/mel.npy"); } },
        { "missing motion", "motion.npy", [] (const std::string& f) { fs::remove (f + "/motion.npy"); } },
        { "truncated mel data", "mel.npy", [] (const std::string& f) { truncateFile (f + "/mel.npy", 5000); } },
        { "truncated motion header", "motion.npy",
          [] (const std::string& f) { truncateFile (f + "/motion.npy", 20); } },
        { "empty motion", "motion.npy", [] (const std::string& f) { truncateFile (f + "/motion.npy", 0); } },
        { "text instead of npy", "mel.npy",
          [] (const std::string& f) { writeText (f + "/mel.npy", "this is not an npy file\n"); } },
        { "mel with 127 bins", "mel.npy",
          [] (const std::string& f) {
              writeNpy (f + "/mel.npy", zeros (180 * 127).data(), { 180, 127 });
          } },
        { "mel one-dimensional", "mel.npy",
          [] (const std::string& f) { writeNpy (f + "/mel.npy", zeros (180).data(), { 180 }); } },
        { "motion with 17 joints", "motion.npy",
          [] (const std::string& f) {
              writeNpy (f + "/motion.npy", zeros (60 * 34).data(), { 60, 17, 2 });
          } },
        { "motion not whole seconds", "motion.npy",
          [] (const std::string& f) {
              writeNpy (f + "/motion.npy", zeros (45 * 26).data(), { 45, 13, 2 });
          } },
        { "mel and motion lengths disagree", "", // the clip's folder is named: neither file is wrong alone
          [] (const std::string& f) {
              writeNpy (f + "/mel.npy", zeros (90 * 128).data(), { 90, 128 });
          } },
        { "int64 motion", "motion.npy",
          [] (const std::string& f)
          {
              std::vector<int64_t> v (60 * 26, 0);
              writeNpy (f + "/motion.npy", v.data(), { 60, 13, 2 });
          } },
        { "mel is a folder", "mel.npy",
          [] (const std::string& f) { fs::remove (f + "/mel.npy"), fs::create_directory (f + "/mel.npy"); } },
    };
    return cases;
}
} // namespace

TEST (Dataset, OpensEveryValidFolderInNumericOrderWithAnyWholeSecondLength)
{
    const auto root = test::tempDir ("ds-order");
    std::vector<int> seconds { 2, 7, 60, 3, 5, 4, 2, 2, 2, 2, 9, 11 }; // folders 0..11: "10" and "11" sort after "9"
    test::writeSplit (root, "train", seconds);
    ConductorDataset d (root, "train", BadFolderPolicy::fail);
    ASSERT_EQ (d.size(), 12);
    for (int k = 0; k < 12; ++k)
    {
        EXPECT_EQ (d.clip (k).name, std::to_string (k));
        EXPECT_EQ (d.clip (k).seconds(), seconds[std::size_t (k)]);
        EXPECT_EQ (d.clip (k).melFrames(), 90 * seconds[std::size_t (k)]);
    }
    EXPECT_EQ (d.totalSeconds(), 109);
    EXPECT_TRUE (d.problems().empty());
}

TEST (Dataset, ReadWindowTakesTheSameSecondsOfMelAndMotion)
{
    const auto root = test::tempDir ("ds-window");
    test::writeSplit (root, "val", { 4, 6 });
    ConductorDataset d (root, "val");
    const int start = 37, frames = 61; // not on a second boundary
    std::vector<float> mel (std::size_t (frames) * 3 * 128), motion (std::size_t (frames) * 26);
    d.readWindow (1, start, frames, mel.data(), motion.data());
    for (int t = 0; t < frames; ++t)
        for (int j = 0; j < 13; ++j)
            ASSERT_EQ (motion[std::size_t (t * 26 + j * 2 + 1)], test::motionValue (1, start + t, j, 1));
    for (int r = 0; r < frames * 3; ++r)
    {
        ASSERT_EQ (mel[std::size_t (r * 128)], test::melValue (1, 3 * start + r, 0));
        ASSERT_EQ (mel[std::size_t (r * 128 + 127)], test::melValue (1, 3 * start + r, 127));
    }
    EXPECT_THROW (d.readWindow (1, 150, 31, mel.data(), motion.data()), Error); // past the 6 s end
    EXPECT_THROW (d.readWindow (1, -1, 10, mel.data(), motion.data()), Error);
}

TEST (Dataset, MemoryMappedAndPositionedReadsGiveTheSameWindow)
{
    const auto root = test::tempDir ("ds-modes");
    test::writeSplit (root, "train", { 5 });
    ConductorDataset positioned (root, "train"), mapped (root, "train");
    mapped.setWindowReads (WindowReads::memoryMap);
    std::vector<float> melA (40 * 3 * 128), melB (melA.size()), motionA (40 * 26), motionB (motionA.size());
    positioned.readWindow (0, 101, 40, melA.data(), motionA.data());
    mapped.readWindow (0, 101, 40, melB.data(), motionB.data());
    EXPECT_EQ (melA, melB);
    EXPECT_EQ (motionA, motionB);
    EXPECT_EQ (melA[0], test::melValue (0, 303, 0));
}

TEST (Dataset, WholeClipsReadBackAsWritten)
{
    const auto root = test::tempDir ("ds-whole");
    test::writeSplit (root, "test", { 3 });
    ConductorDataset d (root, "test");
    const auto mel = d.readMel (0);
    const auto motion = d.readMotion (0);
    ASSERT_EQ (mel.frames, 270);
    ASSERT_EQ (motion.frames, 90);
    EXPECT_EQ (mel.at (269, 5), test::melValue (0, 269, 5));
    EXPECT_EQ (motion.x (89, 12), test::motionValue (0, 89, 12, 0));
}

TEST (Dataset, Float64FilesAreReadAsFloat32)
{
    const auto root = test::tempDir ("ds-f64");
    test::writeSplit (root, "train", { 2 });
    std::vector<double> mel (180 * 128, 0.25), motion (60 * 26, 0.5);
    writeNpy (root + "/train/0/mel.npy", mel.data(), { 180, 128 });
    writeNpy (root + "/train/0/motion.npy", motion.data(), { 60, 13, 2 });
    ConductorDataset d (root, "train", BadFolderPolicy::fail);
    std::vector<float> m (30 * 3 * 128), x (30 * 26);
    d.readWindow (0, 10, 30, m.data(), x.data());
    EXPECT_EQ (m[100], 0.25f);
    EXPECT_EQ (x[100], 0.5f);
}

TEST (Dataset, EveryBadFileGivesOneLineErrorNamingItWhenFailing)
{
    for (const auto& c : badCases())
    {
        const auto root = test::tempDir ("ds-bad-fail");
        test::writeSplit (root, "train", { 2, 2, 2 });
        c.spoil (root + "/train/1");
        const auto file = root + "/train/1" + (c.badFile.empty() ? "" : "/" + c.badFile);
        try
        {
            ConductorDataset d (root, "train", BadFolderPolicy::fail);
            ADD_FAILURE() << c.name << ": no error";
        }
        catch (const Error& e)
        {
            const std::string what = e.what();
            EXPECT_EQ (what.rfind (file, 0), 0u) << c.name << ": " << what;
            EXPECT_EQ (what.find ('\n'), std::string::npos) << c.name << ": " << what;
            EXPECT_GT (what.size(), file.size() + 5) << c.name << ": says what is wrong";
        }
    }
}

TEST (Dataset, AClipWhoseMelAndMotionDisagreeNamesItsFolderAndBothLengthsInSeconds)
{
    const auto root = test::tempDir ("ds-lengths");
    test::writeSplit (root, "train", { 2 });
    const std::vector<float> motion (45 * 26 * 2, 0.0f);
    writeNpy (root + "/train/0/motion.npy", motion.data(), { 60, 13, 2 }); // 2 s of motion, 2 s of mel: agrees
    EXPECT_NO_THROW (ConductorDataset (root, "train", BadFolderPolicy::fail));
    writeNpy (root + "/train/0/motion.npy", motion.data(), { 90, 13, 2 }); // 3 s of motion against 2 s of mel
    test::expectErrorMentioning (
        [&] { ConductorDataset (root, "train", BadFolderPolicy::fail); },
        root
            + "/train/0: mel.npy and motion.npy disagree in length: 180 mel frames (2 s at 90 Hz) "
              "against 90 motion frames (3 s at 30 fps)");
}

TEST (Dataset, EveryBadFolderIsSkippedWithItsReasonWhenSkipping)
{
    for (const auto& c : badCases())
    {
        const auto root = test::tempDir ("ds-bad-skip");
        test::writeSplit (root, "train", { 2, 3, 4 });
        c.spoil (root + "/train/1");
        ConductorDataset d (root, "train", BadFolderPolicy::skip);
        ASSERT_EQ (d.size(), 2) << c.name;
        EXPECT_EQ (d.clip (0).name, "0");
        EXPECT_EQ (d.clip (1).name, "2");
        EXPECT_EQ (d.clip (1).seconds(), 4);
        ASSERT_EQ (d.problems().size(), 1u) << c.name;
        EXPECT_EQ (d.problems()[0].rfind (root + "/train/1" + (c.badFile.empty() ? "" : "/" + c.badFile), 0), 0u)
            << c.name << ": " << d.problems()[0];
    }
}

TEST (Dataset, MissingRootSplitOrAllBadFoldersAreErrors)
{
    const auto root = test::tempDir ("ds-missing");
    EXPECT_THROW (ConductorDataset (root + "/nowhere", "train"), Error);
    EXPECT_THROW (ConductorDataset (root, "train"), Error);
    test::writeSplit (root, "train", { 2 });
    fs::remove (root + "/train/0/mel.npy");
    try
    {
        ConductorDataset d (root, "train", BadFolderPolicy::skip);
        ADD_FAILURE() << "no error for a split without valid clips";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find (root + "/train/0/mel.npy"), std::string::npos) << e.what();
    }
}

TEST (Dataset, StrayFilesAndHiddenFoldersAreIgnored)
{
    const auto root = test::tempDir ("ds-stray");
    test::writeSplit (root, "train", { 2 });
    writeText (root + "/train/README.txt", "notes");
    fs::create_directories (root + "/train/.cache");
    ConductorDataset d (root, "train", BadFolderPolicy::fail);
    EXPECT_EQ (d.size(), 1);
}

TEST (Dataset, FingerprintChangesWithTheClips)
{
    const auto a = test::tempDir ("ds-fp-a"), b = test::tempDir ("ds-fp-b");
    test::writeSplit (a, "train", { 2, 3 });
    test::writeSplit (b, "train", { 2, 4 });
    EXPECT_EQ (ConductorDataset (a, "train").fingerprint(), ConductorDataset (a, "train").fingerprint());
    EXPECT_NE (ConductorDataset (a, "train").fingerprint(), ConductorDataset (b, "train").fingerprint());
}
