#include "ExportControl.h"

#include "core/Error.h"

#include <cmath>

namespace ictus
{

void ExportControl::throwIfCancelled (const std::string& path) const
{
    if (cancelled())
        throw Error (path, "export cancelled");
}

void ExportControl::update (double fraction, const std::string& path) const
{
    throwIfCancelled (path);
    if (progress)
        progress (fraction < 0.0 ? 0.0 : (fraction > 1.0 ? 1.0 : fraction));
}

void checkExportableMotion (const Motion& motion, const std::string& path)
{
    if (motion.frames <= 0)
        throw Error (path, "nothing to export: the motion has no frames");
    const std::size_t expected = std::size_t (motion.frames) * layout::joints * layout::coords;
    if (motion.xy.size() != expected)
        throw Error (path, "motion buffer does not match its frame count", std::to_string (expected) + " values",
                     std::to_string (motion.xy.size()));
    for (std::size_t i = 0; i < motion.xy.size(); ++i)
    {
        if (! std::isfinite (motion.xy[i]))
        {
            const std::size_t frame = i / (layout::joints * layout::coords);
            const std::size_t joint = (i / layout::coords) % layout::joints;
            throw Error (path, "motion has a non-finite coordinate at frame " + std::to_string (frame) + ", joint "
                                   + std::to_string (joint));
        }
    }
}

} // namespace ictus
