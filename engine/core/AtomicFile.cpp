#include "core/AtomicFile.h"
#include "ictus/Error.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string_view>
#include <fcntl.h>
#include <unistd.h>

namespace ictus
{

namespace
{
/** The temporary files of the writes under way, for removeTemporaryFilesNow (a slot's path is complete before it is
    marked in use, so a signal handler never reads half a path). */
struct PendingSlot
{
    std::atomic<bool> claimed { false };
    std::atomic<unsigned> version { 0 }; // odd while the path is written; even and non-zero: a write under way
    std::atomic<bool> inUse { false };
    char path[4096] = {};
};
PendingSlot pending[16];

/** Marks a temporary file as under way for its lifetime (a path too long, or more than 16 at once: not marked). */
class PendingTemp
{
public:
    explicit PendingTemp (const std::string& path)
    {
        if (path.size() >= sizeof (pending[0].path))
            return;
        for (auto& s : pending)
            if (! s.claimed.exchange (true))
            {
                s.version.fetch_add (1); // odd: the path is being written
                std::memcpy (s.path, path.c_str(), path.size() + 1);
                s.version.fetch_add (1);
                s.inUse.store (true);
                slot = &s;
                return;
            }
    }
    ~PendingTemp()
    {
        if (slot != nullptr)
            slot->inUse.store (false), slot->claimed.store (false);
    }
    PendingTemp (const PendingTemp&) = delete;
    PendingTemp& operator= (const PendingTemp&) = delete;

private:
    PendingSlot* slot = nullptr;
};

void syncFile (const std::string& path)
{
    const int fd = ::open (path.c_str(), O_RDONLY);
    if (fd >= 0)
    {
        ::fsync (fd);
        ::close (fd);
    }
}
} // namespace

void writeFileAtomically (const std::string& path, const std::function<void (const std::string&)>& writer)
{
    const std::string temp = path + ".tmp-" + std::to_string (::getpid());
    const PendingTemp marked (temp);
    try
    {
        writer (temp);
        syncFile (temp);
    }
    catch (...)
    {
        std::remove (temp.c_str());
        throw;
    }
    if (std::rename (temp.c_str(), path.c_str()) != 0)
    {
        const std::string why = std::strerror (errno);
        std::remove (temp.c_str());
        throw Error (path, "cannot replace file: " + why);
    }
}

void removeTemporaryFilesNow() noexcept
{
    const std::string_view marker = ".tmp-";
    char path[sizeof (pending[0].path)];
    for (auto& s : pending)
    {
        const unsigned before = s.version.load();
        if (! s.inUse.load() || before % 2 != 0)
            continue;
        std::size_t n = 0;
        for (; n + 1 < sizeof path && s.path[n] != '\0'; ++n)
            path[n] = s.path[n];
        path[n] = '\0';
        if (s.version.load() != before || ! s.inUse.load())
            continue; // the slot was let go or taken again while read: not this write's path
        const std::string_view name (path, n);
        if (name.find (marker) != std::string_view::npos) // only ever a temporary file, never a finished one
            ::unlink (path);
    }
}

void writeTextAtomically (const std::string& path, const std::string& text)
{
    writeFileAtomically (path,
                         [&] (const std::string& temp)
                         {
                             std::ofstream out (temp, std::ios::binary);
                             out << text;
                             if (! out.flush())
                                 throw Error (path, "cannot write the file");
                         });
}

} // namespace ictus
