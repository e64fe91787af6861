#include "ExportControl.h"

#include "ictus/Error.h"

#include <algorithm>
#include <cctype>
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

std::string lowerExtension (const std::string& path)
{
    const auto dot = path.find_last_of ('.'), slash = path.find_last_of ('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return {};
    std::string ext = path.substr (dot);
    std::transform (ext.begin(), ext.end(), ext.begin(), [] (unsigned char c) { return char (std::tolower (c)); });
    return ext;
}

} // namespace ictus
