#pragma once

#include "ictus/Types.h"

#include <atomic>
#include <functional>
#include <string>

namespace ictus
{

/** How a long export reports progress and learns that it should stop; both parts are optional. */
struct ExportControl
{
    /** Called now and then with the fraction done, 0 to 1, on the exporting thread. */
    std::function<void (double fraction)> progress;

    /** When set and true, the export stops at the next frame, throws ictus::Error and leaves no file behind. */
    const std::atomic<bool>* cancel = nullptr;

    /** Reports progress and throws ictus::Error ("<path>: export cancelled") when cancelled. */
    void update (double fraction, const std::string& path) const;

    /** Throws ictus::Error ("<path>: export cancelled") when cancelled. */
    void throwIfCancelled (const std::string& path) const;

    /** True when the caller has asked the export to stop. */
    bool cancelled() const { return cancel != nullptr && cancel->load (std::memory_order_relaxed); }
};

/** Checks that motion can be exported: at least one frame, a buffer of frames x 13 x 2, every coordinate finite.
    Throws ictus::Error naming the output path and the first bad frame and joint. */
/** The extension of a path in lower case with its dot (".glb"), or empty when it has none. */
std::string lowerExtension (const std::string& path);

void checkExportableMotion (const Motion& motion, const std::string& path);

} // namespace ictus
