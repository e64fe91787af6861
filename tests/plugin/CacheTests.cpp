// The capture cache: its folder, its size limit, least-recently-used eviction that never removes an open
// instance's cache (a lease, seen across processes), and the tests keeping out of the user's cache.
#include "CaptureCache.h"
#include "PluginTestSupport.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace ictus;
using namespace ictus::test;

namespace
{

/** Gives the test program a temporary cache folder when nobody gave it one (the binary run by hand, not by ctest). */
class TemporaryCacheFolder : public ::testing::Environment
{
public:
    void SetUp() override
    {
        if (juce::SystemStats::getEnvironmentVariable ("ICTUS_CACHE_DIR", {}).isNotEmpty())
            return;
        made = juce::File::createTempFile ("ictus-test-cache");
        made.createDirectory();
        setenv ("ICTUS_CACHE_DIR", made.getFullPathName().toRawUTF8(), 1);
    }
    void TearDown() override
    {
        if (made != juce::File())
            made.deleteRecursively();
    }
    juce::File made;
};
const auto* temporaryCacheFolder = ::testing::AddGlobalTestEnvironment (new TemporaryCacheFolder);

const juce::Time now = juce::Time::getCurrentTime();

/** A capture file of `bytes` zero bytes, last modified `ageSeconds` ago. */
juce::File cacheOf (const juce::File& folder, const juce::String& id, int bytes, int ageSeconds)
{
    const auto file = CaptureCache::fileFor (folder, id);
    folder.createDirectory();
    juce::MemoryBlock zeros (size_t (bytes), true);
    EXPECT_TRUE (file.replaceWithData (zeros.getData(), zeros.getSize()));
    EXPECT_TRUE (file.setLastModificationTime (now - juce::RelativeTime::seconds (ageSeconds)));
    return file;
}

juce::StringArray namesIn (const juce::File& folder)
{
    juce::StringArray names;
    for (const auto& f : folder.findChildFiles (juce::File::findFiles, false, "*"))
        names.add (f.getFileName());
    names.sort (false);
    return names;
}

/** The folder the plugin would use without ICTUS_CACHE_DIR. */
juce::File usersCacheFolder()
{
    const auto xdg = juce::SystemStats::getEnvironmentVariable ("XDG_CACHE_HOME", {});
    return (xdg.isNotEmpty() ? juce::File (xdg) : juce::File ("~/.cache")).getChildFile ("ictus");
}

} // namespace

TEST (CaptureCache, TestsUseTheirOwnCacheFolderNeverTheUsers)
{
    EXPECT_NE (CaptureCache::folder(), usersCacheFolder());
    EXPECT_FALSE (CaptureCache::folder().isAChildOf (usersCacheFolder()));
    EXPECT_NE (makeProcessor()->cacheFile().getParentDirectory(), usersCacheFolder());
}

TEST (CaptureCache, AnInstanceIdFromAProjectNamesAFileInTheFolderNeverAPath)
{
    const juce::File dir (tempDir ("cache-names"));
    EXPECT_EQ (CaptureCache::fileFor (dir, "0a1b-C2"), dir.getChildFile ("capture-0a1b-C2.bin"));
    for (const char* id : { "../../evil", "/etc/passwd", "a\\..\\b", "x_temp1", "" })
        EXPECT_EQ (CaptureCache::fileFor (dir, id).getParentDirectory(), dir) << id;
    EXPECT_EQ (CaptureCache::fileFor (dir, "x_temp1").getFileName(), "capture-x-temp1.bin")
        << "never read as a save in progress";
}

TEST (CaptureCache, EvictionRemovesTheLeastRecentlyUsedFirstUntilTheFolderFits)
{
    const juce::File dir (tempDir ("cache-lru"));
    const auto a = cacheOf (dir, "a", 1000, 400), b = cacheOf (dir, "b", 1000, 300);
    const auto c = cacheOf (dir, "c", 1000, 200), d = cacheOf (dir, "d", 1000, 100);
    dir.getChildFile ("notes.txt").replaceWithText (juce::String::repeatedString ("x", 5000)); // not a capture
    EXPECT_TRUE (CaptureCache::evict (dir, 4000).isEmpty()) << "4000 bytes fit in 4000";
    const auto removed = CaptureCache::evict (dir, 2500);
    EXPECT_EQ (removed, juce::Array<juce::File> ({ a, b }));
    EXPECT_EQ (namesIn (dir), juce::StringArray ({ "capture-c.bin", "capture-d.bin", "notes.txt" }));
    EXPECT_TRUE (CaptureCache::evict (dir, 0).isEmpty()) << "0: no limit";
    EXPECT_EQ (CaptureCache::evict (dir, 1).size(), 2);
    EXPECT_EQ (namesIn (dir), juce::StringArray ({ "notes.txt" }));
}

TEST (CaptureCache, NeverRemovesACacheWhoseLeaseIsHeldNorItsSaveInProgress)
{
    const juce::File dir (tempDir ("cache-leased"));
    const auto a = cacheOf (dir, "a", 1000, 400), b = cacheOf (dir, "b", 1000, 300);
    const auto saving = dir.getChildFile ("capture-a_temp12ab.bin"); // juce::TemporaryFile's name while a saves
    saving.replaceWithText ("half written");
    saving.setLastModificationTime (now - juce::RelativeTime::seconds (500));
    const auto leftover = dir.getChildFile ("capture-gone_temp34cd.bin"); // a save a crash left
    leftover.replaceWithText ("left over");
    {
        CaptureCache::Lease lease (a);
        ASSERT_TRUE (lease.isHeld());
        EXPECT_TRUE (CaptureCache::isLeased (a));
        EXPECT_FALSE (CaptureCache::isLeased (b));
        EXPECT_EQ (CaptureCache::evict (dir, 1), juce::Array<juce::File> ({ b, leftover }));
        EXPECT_EQ (namesIn (dir), juce::StringArray ({ "capture-a.bin", "capture-a.lock", "capture-a_temp12ab.bin" }));
    }
    EXPECT_FALSE (CaptureCache::isLeased (a));
    EXPECT_EQ (namesIn (dir), juce::StringArray ({ "capture-a.bin", "capture-a_temp12ab.bin" }))
        << "its lock file goes with it";
    EXPECT_EQ (CaptureCache::evict (dir, 1).size(), 2) << "given back, it goes like any other";
    EXPECT_EQ (namesIn (dir), juce::StringArray());
}

TEST (CaptureCache, NeverRemovesACacheLeasedByAnotherProcess)
{
    const juce::File dir (tempDir ("cache-other-process"));
    const auto a = cacheOf (dir, "a", 1000, 400);
    const std::string lockPath = dir.getChildFile ("capture-a.lock").getFullPathName().toStdString();
    int ready[2], done[2];
    ASSERT_EQ (pipe (ready), 0);
    ASSERT_EQ (pipe (done), 0);
    const pid_t child = fork();
    ASSERT_GE (child, 0);
    if (child == 0) // another process holding a lease as CaptureCache::Lease does: system calls only, then _exit
    {
        const int fd = ::open (lockPath.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        char byte = fd >= 0 && ::flock (fd, LOCK_SH) == 0 ? 'y' : 'n';
        (void) ! ::write (ready[1], &byte, 1);
        (void) ! ::read (done[0], &byte, 1);
        _exit (0);
    }
    char byte = 0;
    ASSERT_EQ (::read (ready[0], &byte, 1), 1);
    ASSERT_EQ (byte, 'y');
    EXPECT_TRUE (CaptureCache::isLeased (a));
    EXPECT_TRUE (CaptureCache::evict (dir, 1).isEmpty());
    EXPECT_TRUE (a.existsAsFile());
    (void) ! ::write (done[1], &byte, 1);
    int status = 0;
    ASSERT_EQ (waitpid (child, &status, 0), child);
    for (int fd : { ready[0], ready[1], done[0], done[1] })
        ::close (fd);
    EXPECT_FALSE (CaptureCache::isLeased (a)) << "the lease ends with the process";
    EXPECT_EQ (CaptureCache::evict (dir, 1), juce::Array<juce::File> ({ a }));
}

TEST (CaptureCache, AClosedInstanceLeavesNoLockFileBehind)
{
    const juce::File dir (tempDir ("cache-nothing-saved"));
    {
        ScopedEnvironment cacheDir ("ICTUS_CACHE_DIR", dir.getFullPathName());
        auto p = makeProcessor();
        EXPECT_TRUE (p->holdsCacheLease());
        EXPECT_EQ (namesIn (dir), juce::StringArray ({ p->cacheFile().withFileExtension ("lock").getFileName() }));
    }
    EXPECT_EQ (namesIn (dir), juce::StringArray());
    dir.getChildFile ("capture-crashed.lock").create(); // left by a process that ended without giving its lease back
    CaptureCache::evict (dir, 0);
    EXPECT_EQ (namesIn (dir), juce::StringArray()) << "stale lock files go";
}

TEST (CaptureCache, ABadLimitFallsBackToTheDefaultWithAMessage)
{
    juce::String problem;
    EXPECT_EQ (CaptureCache::parseLimit ({}, problem), CaptureCache::defaultLimitBytes);
    EXPECT_TRUE (problem.isEmpty());
    EXPECT_EQ (CaptureCache::defaultLimitBytes, std::int64_t (2) << 30);
    EXPECT_EQ (CaptureCache::parseLimit (" 512 ", problem), std::int64_t (512) << 20);
    EXPECT_TRUE (problem.isEmpty());
    EXPECT_EQ (CaptureCache::parseLimit ("0", problem), 0) << "no limit";
    for (const char* bad : { "abc", "-5", "1.5", "12abc", "2GB", "99999999999999999999" })
    {
        EXPECT_EQ (CaptureCache::parseLimit (bad, problem), CaptureCache::defaultLimitBytes) << bad;
        EXPECT_TRUE (problem.contains ("ICTUS_CACHE_LIMIT_MB") && problem.contains (bad)
                     && problem.contains ("2048 MB"))
            << problem;
    }
    ScopedEnvironment limit ("ICTUS_CACHE_LIMIT_MB", "lots");
    auto p = makeProcessor(); // says so in its status line and runs as usual
    EXPECT_TRUE (p->stateMessage().contains ("ICTUS_CACHE_LIMIT_MB \"lots\"")) << p->stateMessage();
    EXPECT_TRUE (p->holdsCacheLease());
}

TEST (CaptureCache, ALoadedCacheCountsAsRecentlyUsed)
{
    const juce::File dir (tempDir ("cache-loaded"));
    ScopedEnvironment cacheDir ("ICTUS_CACHE_DIR", dir.getFullPathName());
    juce::MemoryBlock state;
    juce::File loaded;
    {
        FakePlayHead head;
        auto a = playedProcessor (head, 2.0);
        a->getStateInformation (state);
        loaded = a->cacheFile();
        a->setPlayHead (nullptr);
    } // the destructor saves the cache
    ASSERT_TRUE (loaded.existsAsFile());
    loaded.setLastModificationTime (now - juce::RelativeTime::days (2));
    const auto other = cacheOf (dir, "other", int (loaded.getSize()), 24 * 3600);
    {
        auto b = makeProcessor();
        b->setStateInformation (state.getData(), int (state.getSize()));
        ASSERT_EQ (b->timeline().end(), 2 * CaptureTimeline::rate);
        EXPECT_GT (loaded.getLastModificationTime(), now - juce::RelativeTime::seconds (60)) << "touched when loaded";
    }
    EXPECT_EQ (CaptureCache::evict (dir, loaded.getSize() + 1), juce::Array<juce::File> ({ other }))
        << "the cache loaded last stays, though it was written before the other";
    EXPECT_TRUE (loaded.existsAsFile());
}

TEST (CaptureCache, AProcessorsOpenCacheSurvivesEvictionByAnotherProcessor)
{
    const juce::File dir (tempDir ("cache-open"));
    ScopedEnvironment cacheDir ("ICTUS_CACHE_DIR", dir.getFullPathName());
    ScopedEnvironment limit ("ICTUS_CACHE_LIMIT_MB", "1");
    FakePlayHead head;
    auto a = playedProcessor (head, 2.0);
    const auto open = a->cacheFile();
    ASSERT_TRUE (waitFor ([&] { return open.existsAsFile(); })) << "its writer saves it 3 s after the audio stops";
    open.setLastModificationTime (now - juce::RelativeTime::days (1)); // the least recently used
    const auto junk = cacheOf (dir, "closed", 1 << 20, 3600);
    auto b = makeProcessor(); // evicts the folder to 1 MiB on its writer's thread
    EXPECT_TRUE (waitFor ([&] { return ! junk.exists(); })) << "the closed instance's cache goes";
    EXPECT_TRUE (open.existsAsFile()) << "the open one stays";
    a->setPlayHead (nullptr);
    a.reset(); // closed: saves its cache once more and gives its lease back
    open.setLastModificationTime (now - juce::RelativeTime::days (1));
    const auto newer = cacheOf (dir, "newer", 1 << 20, 60);
    b->writer().evictCache();
    EXPECT_FALSE (open.exists()) << "closed, the least recently used goes first";
    EXPECT_TRUE (newer.existsAsFile());
}
