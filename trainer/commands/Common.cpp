#include "commands/Commands.h"
#include "api/Conductor.h"
#include "core/Error.h"
#include "core/Format.h"
#include "core/Threads.h"

#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;

namespace ictus::cli
{

std::string defaultModelPath()
{
    const char* override = std::getenv ("ICTUS_DEFAULT_MODEL");
    if (override != nullptr && *override != 0)
        return override;
    std::vector<fs::path> candidates;
    std::error_code ec;
    const auto exe = fs::read_symlink ("/proc/self/exe", ec);
    if (! ec)
    {
        candidates.push_back (exe.parent_path() / "../../resources/models/default.ictus"); // build/trainer/ictus
        candidates.push_back (exe.parent_path() / "../share/ictus/default.ictus");          // an installed tree
    }
    candidates.push_back (fs::path (ICTUS_SOURCE_DIR) / "resources/models/default.ictus");
    for (const auto& c : candidates)
        if (fs::exists (c, ec))
            return fs::weakly_canonical (c).string();
    return (fs::path (ICTUS_SOURCE_DIR) / "resources/models/default.ictus").string();
}

void warnIfAudioEndsEarly (const std::string& path, double start, double asked, double got)
{
    if (asked > 0.0 && got < asked - 0.05)
        std::fprintf (stderr, "warning: %s ends at %s s, before the %s s asked for: only its %s s from --start %s are used\n", path.c_str(),
                      formatNumber (start + got, 1).c_str(), formatNumber (start + asked, 1).c_str(), formatNumber (got, 1).c_str(), formatNumber (start).c_str());
}

std::unique_ptr<Conductor> loadConductor (const std::string& given)
{
    const auto path = given.empty() ? defaultModelPath() : given;
    if (! fs::exists (path))
        throw Error (path, "model not found" + std::string (given.empty() ? " (the bundled default model)" : ""));
    return Conductor::load (path);
}

} // namespace ictus::cli
