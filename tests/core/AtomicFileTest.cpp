#include "core/AtomicFile.h"
#include "ictus/Error.h"
#include "TestSupport.h"

#include <filesystem>
#include <fstream>

using namespace ictus;

TEST (AtomicFile, FailedWriteLeavesOldFileAndNoTemporary)
{
    const auto dir = test::tempDir ("atomic");
    const auto path = dir + "/f.txt";
    std::ofstream (path) << "old";
    EXPECT_THROW (writeFileAtomically (path,
                                       [] (const std::string& temp)
                                       {
                                           std::ofstream (temp) << "half";
                                           throw Error ("crash while writing");
                                       }),
                  Error);
    std::string content;
    std::ifstream (path) >> content;
    EXPECT_EQ (content, "old");
    EXPECT_EQ (std::distance (std::filesystem::directory_iterator (dir), std::filesystem::directory_iterator()), 1);
}

TEST (AtomicFile, SuccessfulWriteReplacesFile)
{
    const auto path = test::tempDir ("atomic2") + "/f.txt";
    writeFileAtomically (path, [] (const std::string& temp) { std::ofstream (temp) << "new"; });
    std::string content;
    std::ifstream (path) >> content;
    EXPECT_EQ (content, "new");
}

TEST (AtomicFile, TextIsWrittenWholeAndAnUnwritablePlaceIsAnError)
{
    const auto path = test::tempDir ("atomic3") + "/t.txt";
    writeTextAtomically (path, "two\nlines\n");
    std::ifstream in (path);
    EXPECT_EQ (std::string (std::istreambuf_iterator<char> (in), {}), "two\nlines\n");
    EXPECT_THROW (writeTextAtomically ("/nonexistent-dir/t.txt", "x"), Error);
}

TEST (AtomicFile, TheTemporaryFilesOfWritesUnderWayCanBeRemovedAtOnceAndOnlyThose)
{
    const auto dir = test::tempDir ("atomic-pending");
    std::ofstream (dir + "/earlier.txt.tmp-1") << "not a write of this process";
    bool seen = false, gone = false;
    EXPECT_THROW (writeFileAtomically (dir + "/outer.bin",
                                       [&] (const std::string& outer)
                                       {
                                           std::ofstream (outer) << "half";
                                           writeFileAtomically (dir + "/inner.txt",
                                                                [&] (const std::string& inner)
                                                                {
                                                                    std::ofstream (inner) << "half";
                                                                    seen = std::filesystem::exists (outer)
                                                                           && std::filesystem::exists (inner);
                                                                    removeTemporaryFilesNow(); // as a signal would
                                                                    gone = ! std::filesystem::exists (outer)
                                                                           && ! std::filesystem::exists (inner);
                                                                    throw Error ("the process ends here");
                                                                });
                                       }),
                  Error);
    EXPECT_TRUE (seen);
    EXPECT_TRUE (gone) << "both writes' temporary files, the nested one too";
    EXPECT_TRUE (std::filesystem::exists (dir + "/earlier.txt.tmp-1")) << "a file no write of ours made stays";
    writeTextAtomically (dir + "/after.txt", "done");
    removeTemporaryFilesNow(); // no write under way: nothing to remove
    EXPECT_TRUE (std::filesystem::exists (dir + "/after.txt"));
}
