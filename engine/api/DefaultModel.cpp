#include "api/DefaultModel.h"

#include "ictus/Conductor.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace ictus
{

namespace
{
/** The folder of the file this code was loaded from: the plugin's .so inside a .vst3, or the program. */
fs::path engineFolder()
{
    std::error_code ec;
    Dl_info info {};
    if (dladdr (reinterpret_cast<void*> (&defaultModelCandidates), &info) != 0 && info.dli_fname != nullptr)
    {
        // For the main program glibc gives argv[0], which may be a bare name found on $PATH: /proc/self/exe then.
        const fs::path file (info.dli_fname);
        if (file.has_parent_path() && fs::exists (file, ec))
            return fs::weakly_canonical (file, ec).parent_path();
    }
    const auto exe = fs::read_symlink ("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path();
}
} // namespace

std::vector<std::string> defaultModelCandidates()
{
    const char* override = std::getenv ("ICTUS_DEFAULT_MODEL");
    if (override != nullptr && *override != 0)
        return { override };
    std::vector<std::string> out;
    const auto folder = engineFolder();
    if (! folder.empty())
        for (const char* relative : { "../Resources/default.ictus", // Ictus.vst3/Contents/x86_64-linux/Ictus.so
                                      "default.ictus",              // beside the Standalone
                                      "../../resources/models/default.ictus", // build/trainer/ictus in the source tree
                                      "../share/ictus/default.ictus" })       // an installed tree (bin/, share/ictus/)
            out.push_back ((folder / relative).lexically_normal().string());
#ifdef ICTUS_SOURCE_DIR
    out.push_back ((fs::path (ICTUS_SOURCE_DIR) / "resources/models/default.ictus").string());
#endif
    return out;
}

std::string defaultModelPlaces()
{
    std::string out;
    for (const auto& c : defaultModelCandidates())
        out += (out.empty() ? "" : ", ") + c;
    return out;
}

std::string defaultModelPath()
{
    std::error_code ec;
    for (const auto& c : defaultModelCandidates())
        if (fs::is_regular_file (c, ec))
            return fs::weakly_canonical (c, ec).string();
    return {};
}

} // namespace ictus
