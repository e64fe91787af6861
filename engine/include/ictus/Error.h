#pragma once

#include <stdexcept>
#include <string>

namespace ictus
{

/** The one exception type the engine throws: a message with its context (file, expected versus actual). */
class Error : public std::runtime_error
{
public:
    /** An error with a plain message. */
    explicit Error (const std::string& message);

    /** An error about a file: "<file>: <problem>". */
    Error (const std::string& file, const std::string& problem);

    /** An error about a file with what was expected and what was found: "<file>: <problem> (expected X, got Y)". */
    Error (const std::string& file, const std::string& problem, const std::string& expected, const std::string& actual);

    /** The file the error is about, or empty. */
    const std::string& file() const noexcept { return filePath; }

private:
    std::string filePath;
};

/** Throws ictus::Error with the message when the condition is false. */
inline void check (bool condition, const std::string& message)
{
    if (! condition)
        throw Error (message);
}

} // namespace ictus
