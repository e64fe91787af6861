#include "CaptureCache.h"

#include <algorithm>
#include <cctype>
#include <vector>

#if JUCE_LINUX || JUCE_MAC || JUCE_BSD
 #include <cerrno>
 #include <fcntl.h>
 #include <sys/file.h>
 #include <sys/stat.h>
 #include <unistd.h>
 #define ICTUS_FLOCK_LEASES 1
#else
 #include <map>
 #include <mutex>
 #define ICTUS_FLOCK_LEASES 0
#endif

namespace ictus
{

namespace
{

/** The instance a capture file belongs to: capture-<id>.bin, or capture-<id>_tempXXXX.bin while a save writes it. */
juce::String ownerStem (const juce::File& captureFile)
{
    const auto stem = captureFile.getFileNameWithoutExtension();
    const auto temp = stem.lastIndexOf ("_temp");
    return temp > 0 ? stem.substring (0, temp) : stem;
}

juce::File lockFor (const juce::File& captureFile)
{
    return captureFile.getSiblingFile (ownerStem (captureFile) + ".lock");
}

#if ICTUS_FLOCK_LEASES

/** Whether an open file is still the one at a path (an eviction may have removed it while we waited for it). */
bool isAt (int fd, const char* path)
{
    struct stat opened
    {
    }, named {};
    return ::fstat (fd, &opened) == 0 && ::stat (path, &named) == 0 && opened.st_dev == named.st_dev
           && opened.st_ino == named.st_ino;
}

/** Opens a lock file and flock()s it (operation), trying up to `tries` times 1 ms apart while another holds it;
    -1 when it cannot. flock() locks belong to the open file, so this conflicts with leases of this process too. */
int openLocked (const juce::File& lockFile, int operation, bool create, int tries)
{
    const auto path = lockFile.getFullPathName();
    for (int attempt = 0; attempt < tries; ++attempt)
    {
        const int fd = ::open (path.toRawUTF8(), O_RDWR | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
        if (fd < 0)
            return -1;
        if (::flock (fd, operation) == 0)
        {
            if (isAt (fd, path.toRawUTF8()))
                return fd;
            ::close (fd); // removed by an eviction while we waited: lock the one there now
            continue;
        }
        const int error = errno;
        ::close (fd);
        if (error != EWOULDBLOCK)
            return -1;
        juce::Thread::sleep (1);
    }
    return -1;
}

int acquireLease (const juce::File& lockFile)
{
    return openLocked (lockFile, LOCK_SH | LOCK_NB, true, 1000); // an eviction holds it for a moment only
}

void releaseLease (int fd, const juce::File& lockFile)
{
    if (fd < 0)
        return;
    if (::flock (fd, LOCK_EX | LOCK_NB) == 0 && isAt (fd, lockFile.getFullPathName().toRawUTF8()))
        ::unlink (lockFile.getFullPathName().toRawUTF8()); // nobody else holds it
    ::close (fd);
}

/** Runs action while nobody holds a lease on the lock file, then removes the lock file; false (action not run)
    when a lease is held. */
template<typename Action>
bool whileUnleased (const juce::File& lockFile, Action&& action)
{
    const int fd = openLocked (lockFile, LOCK_EX | LOCK_NB, true, 1);
    if (fd < 0)
        return false;
    action();
    ::unlink (lockFile.getFullPathName().toRawUTF8());
    ::close (fd);
    return true;
}

bool leased (const juce::File& lockFile)
{
    const int fd = ::open (lockFile.getFullPathName().toRawUTF8(), O_RDWR | O_CLOEXEC);
    if (fd < 0)
        return false;
    const bool held = ::flock (fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    ::close (fd);
    return held;
}

#else // no flock(): leases are seen in this process only

std::mutex registryLock;
std::map<juce::String, int> leaseCounts; // lock file path -> leases held

int acquireLease (const juce::File& lockFile)
{
    std::lock_guard<std::mutex> guard (registryLock);
    ++leaseCounts[lockFile.getFullPathName()];
    return 0;
}

void releaseLease (int fd, const juce::File& lockFile)
{
    std::lock_guard<std::mutex> guard (registryLock);
    if (fd >= 0 && --leaseCounts[lockFile.getFullPathName()] <= 0)
        leaseCounts.erase (lockFile.getFullPathName());
}

template<typename Action>
bool whileUnleased (const juce::File& lockFile, Action&& action)
{
    std::lock_guard<std::mutex> guard (registryLock);
    if (leaseCounts.count (lockFile.getFullPathName()) > 0)
        return false;
    action();
    lockFile.deleteFile();
    return true;
}

bool leased (const juce::File& lockFile)
{
    std::lock_guard<std::mutex> guard (registryLock);
    return leaseCounts.count (lockFile.getFullPathName()) > 0;
}

#endif

struct CaptureEntry
{
    juce::File file;
    std::int64_t size = 0;
    juce::int64 modifiedMs = 0;
};

/** The folder's capture files (saves in progress too), least recently modified first. */
std::vector<CaptureEntry> captureFiles (const juce::File& folder)
{
    std::vector<CaptureEntry> entries;
    for (const auto& f : folder.findChildFiles (juce::File::findFiles, false, "capture-*.bin"))
        entries.push_back ({ f, f.getSize(), f.getLastModificationTime().toMilliseconds() });
    std::sort (entries.begin(), entries.end(),
               [] (const CaptureEntry& a, const CaptureEntry& b) {
                   return a.modifiedMs != b.modifiedMs ? a.modifiedMs < b.modifiedMs
                                                       : a.file.getFileName() < b.file.getFileName();
               });
    return entries;
}

/** Removes the lock files nobody holds (left by a process that ended without giving its lease back). */
void removeStaleLocks (const juce::File& folder)
{
    for (const auto& lock : folder.findChildFiles (juce::File::findFiles, false, "capture-*.lock"))
        whileUnleased (lock, [] {});
}

} // namespace

juce::File CaptureCache::folder()
{
    const auto env = juce::SystemStats::getEnvironmentVariable ("ICTUS_CACHE_DIR", {});
    if (env.isNotEmpty())
        return juce::File (env);
    const auto xdg = juce::SystemStats::getEnvironmentVariable ("XDG_CACHE_HOME", {});
    const auto base = xdg.isNotEmpty() ? juce::File (xdg) : juce::File ("~/.cache");
    return base.getChildFile ("ictus");
}

juce::File CaptureCache::fileFor (const juce::File& dir, const juce::String& instanceId)
{
    // The id comes from a saved project: only its letters, digits and dashes name the file, never a path.
    // Byte by byte: decoding a malformed UTF-8 id read past its end (tests/fuzz, PluginStateFuzzer).
    std::string name ("capture-");
    for (const char* p = instanceId.toRawUTF8(); *p != 0; ++p)
        name += std::isalnum (static_cast<unsigned char> (*p)) != 0 ? *p : '-';
    return dir.getChildFile (juce::String (name + ".bin"));
}

std::int64_t CaptureCache::limitFromEnvironment (juce::String& problem)
{
    return parseLimit (juce::SystemStats::getEnvironmentVariable ("ICTUS_CACHE_LIMIT_MB", {}), problem);
}

std::int64_t CaptureCache::parseLimit (const juce::String& text, juce::String& problem)
{
    problem = {};
    const auto t = text.trim();
    if (t.isEmpty())
        return defaultLimitBytes;
    if (! t.containsOnly ("0123456789") || t.length() > 9) // up to 999,999,999 MiB (about 1 EB) fits in 64 bits
    {
        problem = "ICTUS_CACHE_LIMIT_MB \"" + text
                  + "\" is not a whole number of MB (0: no limit); the audio cache keeps to "
                  + juce::String (defaultLimitBytes >> 20) + " MB";
        return defaultLimitBytes;
    }
    return std::int64_t (t.getLargeIntValue()) << 20;
}

void CaptureCache::touch (const juce::File& cacheFile)
{
    cacheFile.setLastModificationTime (juce::Time::getCurrentTime());
}

juce::Array<juce::File> CaptureCache::evict (const juce::File& dir, std::int64_t limitBytes)
{
    juce::Array<juce::File> removed;
    if (! dir.isDirectory())
        return removed;
    auto entries = captureFiles (dir);
    std::int64_t total = 0;
    for (const auto& e : entries)
        total += e.size;
    for (const auto& e : entries)
    {
        if (limitBytes <= 0 || total <= limitBytes)
            break;
        const bool unleased = whileUnleased (lockFor (e.file), [&] { e.file.deleteFile(); });
        if (unleased && ! e.file.exists())
            total -= e.size, removed.add (e.file);
    }
    removeStaleLocks (dir);
    return removed;
}

bool CaptureCache::isLeased (const juce::File& cacheFile)
{
    return leased (lockFor (cacheFile));
}

CaptureCache::Lease::Lease (const juce::File& cacheFile) : cache (cacheFile)
{
    cache.getParentDirectory().createDirectory();
    handle = acquireLease (lockFor (cache));
    held = handle >= 0;
}

CaptureCache::Lease::~Lease()
{
    release();
}

CaptureCache::Lease::Lease (Lease&& other) noexcept
    : cache (std::move (other.cache)), handle (other.handle), held (other.held)
{
    other.handle = -1;
    other.held = false;
    other.cache = juce::File();
}

CaptureCache::Lease& CaptureCache::Lease::operator= (Lease&& other) noexcept
{
    if (this != &other)
    {
        release();
        cache = std::move (other.cache);
        handle = other.handle;
        held = other.held;
        other.handle = -1;
        other.held = false;
        other.cache = juce::File();
    }
    return *this;
}

void CaptureCache::Lease::release()
{
    if (held)
        releaseLease (handle, lockFor (cache));
    handle = -1;
    held = false;
}

} // namespace ictus
