#include "core/AtomicFile.h"
#include "ictus/Error.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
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
    std::atomic<bool> claimed { false }, inUse { false };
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
                std::memcpy (s.path, path.c_str(), path.size() + 1);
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
    for (auto& s : pending)
        if (s.inUse.load())
            ::unlink (s.path);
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
