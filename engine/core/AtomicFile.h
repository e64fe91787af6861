#pragma once

#include <functional>
#include <string>

namespace ictus
{

/** Writes a file atomically: the writer fills a temporary file beside the target, which is renamed over it only
    when the writer returns normally. On any exception the temporary file is removed and the target is untouched. */
void writeFileAtomically (const std::string& path, const std::function<void (const std::string& tempPath)>& writer);

/** Writes text to a file atomically (writeFileAtomically); throws ictus::Error naming the file when it cannot. */
void writeTextAtomically (const std::string& path, const std::string& text);

} // namespace ictus
