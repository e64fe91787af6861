#include "ictus/Error.h"

namespace ictus
{

Error::Error (const std::string& message) : std::runtime_error (message) {}

Error::Error (const std::string& file, const std::string& problem)
    : std::runtime_error (file + ": " + problem), filePath (file)
{
}

Error::Error (const std::string& file, const std::string& problem, const std::string& expected,
              const std::string& actual)
    : std::runtime_error (file + ": " + problem + " (expected " + expected + ", got " + actual + ")"), filePath (file)
{
}

} // namespace ictus
