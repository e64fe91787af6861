#include "core/AtomicFile.h"
#include "ictus/Error.h"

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
