#pragma once

#include <functional>
#include <string>

namespace ictus
{

/** Writes a file atomically: the writer fills a temporary file beside the target, which is renamed over it only
    when the writer returns normally. On any exception the temporary file is removed and the target is untouched. */
void writeFileAtomically (const std::string& path, const std::function<void (const std::string& tempPath)>& writer);

/** Removes the temporary files of the writes under way (none when none are). Async-signal-safe: for a signal
    handler that ends the process, so that an interrupted write leaves nothing behind. */
void removeTemporaryFilesNow() noexcept;

/** Writes text to a file atomically (writeFileAtomically); throws ictus::Error naming the file when it cannot. */
void writeTextAtomically (const std::string& path, const std::string& text);

} // namespace ictus
