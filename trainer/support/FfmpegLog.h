#pragma once

#include <cstdio>

namespace ictus::cli
{

/** Routes FFmpeg's messages through the CLI: errors (and, with verbose, warnings too) as "warning: FFmpeg (vorbis):
    ..." lines; without verbose each kind of message is printed once and its repeats only counted. */
void installFfmpegLog (const bool* verbose, std::FILE* out = stderr);

/** Prints how often each message printed once was repeated ("... 1999 more times"), then forgets the counts. */
void printFfmpegLogSummary();

} // namespace ictus::cli
