#pragma once

#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

namespace ictus::cli
{

/** A JSON-lines log: one object a line, flushed at once so a killed run keeps every line it logged. */
class JsonLog
{
public:
    /** Opens (appending when resuming) the log at path. Throws ictus::Error when it cannot be written. */
    JsonLog (const std::string& path, bool append);

    /** Writes one record. */
    void write (const nlohmann::json& record);

    /** The log's path. */
    const std::string& path() const { return filePath; }

    /** Reads every record of a log (for reports); unreadable lines are skipped. */
    static std::vector<nlohmann::json> read (const std::string& path);

private:
    std::string filePath;
    std::ofstream out;
};

} // namespace ictus::cli
