#include "support/JsonLog.h"
#include "ictus/Error.h"

namespace ictus::cli
{

JsonLog::JsonLog (const std::string& path, bool append)
    : filePath (path), out (path, append ? std::ios::app : std::ios::trunc)
{
    if (! out)
        throw Error (path, "cannot write the training log");
}

void JsonLog::write (const nlohmann::json& record)
{
    out << record.dump() << '\n';
    out.flush();
    if (! out)
        throw Error (filePath, "cannot write the training log (disk full?)");
}

std::vector<nlohmann::json> JsonLog::read (const std::string& path)
{
    std::vector<nlohmann::json> records;
    std::ifstream in (path);
    for (std::string line; std::getline (in, line);)
    {
        auto record = nlohmann::json::parse (line, nullptr, false);
        if (! record.is_discarded())
            records.push_back (std::move (record));
    }
    return records;
}

} // namespace ictus::cli
