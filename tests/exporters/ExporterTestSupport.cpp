#include "ExporterTestSupport.h"

#include <array>
#include <dirent.h>
#include <memory>

namespace ictus::test
{

int entriesIn (const std::string& folder)
{
    int count = 0;
    if (DIR* dir = ::opendir (folder.c_str()))
    {
        while (dirent* entry = ::readdir (dir))
            if (std::string (entry->d_name) != "." && std::string (entry->d_name) != "..")
                ++count;
        ::closedir (dir);
    }
    return count;
}

long long fileSize (const std::string& path)
{
    struct stat info;
    return ::stat (path.c_str(), &info) == 0 ? (long long) info.st_size : -1;
}

bool gltfValidatorAvailable()
{
    return std::system ("node --version > /dev/null 2>&1") == 0
           && exists (repoPath ("scripts/npm/node_modules/gltf-validator/package.json"));
}

int runGltfValidator (const std::string& file, std::string& output)
{
    const std::string command = "node '" + repoPath ("scripts/npm/validate.js") + "' '" + file + "' 2>&1";
    std::unique_ptr<FILE, decltype (&pclose)> pipe (popen (command.c_str(), "r"), &pclose);
    if (! pipe)
        return -1;
    std::array<char, 512> chunk;
    while (std::fgets (chunk.data(), int (chunk.size()), pipe.get()) != nullptr)
        output += chunk.data();
    const int status = pclose (pipe.release());
    return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

} // namespace ictus::test
