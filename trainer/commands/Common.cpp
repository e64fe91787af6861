#include "commands/Commands.h"
#include "core/Format.h"

#include <cstdio>

namespace ictus::cli
{

void warnIfAudioEndsEarly (const std::string& path, double start, double asked, double got)
{
    if (asked > 0.0 && got < asked - 0.05)
        std::fprintf (stderr,
                      "warning: %s ends at %s s, before the %s s asked for: only its %s s from --start %s are used\n",
                      path.c_str(), formatNumber (start + got, 1).c_str(), formatNumber (start + asked, 1).c_str(),
                      formatNumber (got, 1).c_str(), formatNumber (start).c_str());
}

} // namespace ictus::cli
