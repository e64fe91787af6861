#include "TestSupport.h"

#include "ictus/Error.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace ictus::test
{

namespace
{
std::vector<std::string>& createdDirs()
{
    static auto* dirs = new std::vector<std::string>(); // never destroyed: used from the atexit handler
    return *dirs;
}

void removeCreatedDirs()
{
    for (auto& d : createdDirs())
    {
        std::error_code ec;
        fs::remove_all (d, ec);
    }
}
} // namespace

std::string repoPath (const std::string& relative)
{
    const fs::path root (ICTUS_SOURCE_DIR);
    return relative.empty() ? root.string() : (root / relative).string();
}

std::string referencePath (const std::string& relative)
{
    const auto ref = fs::path (ICTUS_SOURCE_DIR) / ".." / "shared" / "reference";
    if (! fs::exists (ref / "README.md"))
        return {};
    return relative.empty() ? ref.lexically_normal().string() : (ref / relative).lexically_normal().string();
}

std::string tempDir (const std::string& name)
{
    static std::once_flag once;
    std::call_once (once, [] { std::atexit (removeCreatedDirs); });
    const auto dir = fs::temp_directory_path() / ("ictus-test-" + std::to_string (::getpid()) + "-" + name);
    fs::remove_all (dir);
    fs::create_directories (dir);
    createdDirs().push_back (dir.string());
    return dir.string();
}

std::string fileText (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    return std::string ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char>());
}

std::string writtenTo (std::FILE* file)
{
    std::fflush (file);
    std::rewind (file);
    std::string text;
    for (int c; (c = std::fgetc (file)) != EOF;)
        text += char (c);
    return text;
}

void expectErrorMentioning (const std::function<void()>& f, const std::string& words)
{
    try
    {
        f();
        ADD_FAILURE() << "no error; expected one mentioning \"" << words << "\"";
    }
    catch (const Error& e)
    {
        EXPECT_NE (std::string (e.what()).find (words), std::string::npos) << e.what();
    }
}

} // namespace ictus::test
