#pragma once

// What every fuzz target shares. The readers take paths, so each input is written to a scratch file first (in
// /dev/shm where it exists: memory, not disk). Bad input must be refused with an ictus::Error that says something
// (issue 31: an unclear refusal is a bug); any other exception escaping a reader aborts the run as a crash would.

#include "ictus/Error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <unistd.h>

namespace ictus::fuzz
{

/** The scratch files of this process, removed when it exits normally. */
struct ScratchFiles
{
    std::set<std::string> paths;
    ~ScratchFiles()
    {
        for (const auto& p : paths)
            std::filesystem::remove_all (p);
    }
};

/** The scratch file of this process with the given suffix (the readers look at some suffixes). */
inline std::string scratchPath (const std::string& suffix)
{
    static ScratchFiles files;
    const char* dir =
        access ("/dev/shm", W_OK) == 0 ? "/dev/shm" : (std::getenv ("TMPDIR") ? std::getenv ("TMPDIR") : "/tmp");
    auto path = std::string (dir) + "/ictus-fuzz-" + std::to_string (getpid()) + suffix;
    files.paths.insert (path);
    return path;
}

/** Writes the bytes to the scratch file with that suffix and returns its path. */
inline std::string writeScratch (const void* data, std::size_t size, const std::string& suffix = ".bin")
{
    const auto path = scratchPath (suffix);
    std::ofstream out (path, std::ios::binary | std::ios::trunc);
    out.write (static_cast<const char*> (data), std::streamsize (size));
    return path;
}

/** Stops the run the way a crash would, so that libFuzzer keeps the input. */
[[noreturn]] inline void fail (const std::string& why)
{
    std::fprintf (stderr, "fuzz: %s\n", why.c_str());
    std::abort();
}

/** Runs f: success, or an ictus::Error with a message (a clean refusal), pass; anything else fails the run. */
template<typename F>
void expectSuccessOrRefusal (F&& f)
{
    try
    {
        f();
    }
    catch (const ictus::Error& e)
    {
        if (std::string (e.what()).empty())
            fail ("an ictus::Error without a message");
    }
    catch (const std::exception& e)
    {
        fail (std::string ("an exception that is not an ictus::Error escaped: ") + e.what());
    }
}

} // namespace ictus::fuzz
