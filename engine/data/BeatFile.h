#pragma once

#include "ictus/Types.h"

#include <string>

// Beat lists a user brings (a DAW's tempo map exported as markers, an annotation, a tracker's output), for a
// beat-phase model to follow instead of the beats it would find itself.

namespace ictus
{

/** Parses a beat list, one beat per line: "TIME [POSITION]", or Audacity's label export "START<tab>END[<tab>LABEL]"
    with the label as the position. TIME in seconds from the audio's start; POSITION the beat's 1-based place in
    its bar (1 on downbeats, as madmom and mir_eval write .beats files), given on every line or on none. Fields may
    be separated by spaces, tabs or commas; blank lines and lines starting with '#' are skipped. With positions the
    grid has bars (each bar's conducted beats: its largest position; an unfinished last bar counts as the one
    before it). Throws ictus::Error naming `source` and the line for anything else: text, times that do not rise,
    positions that do not count 1, 2, ... within a bar, fewer than two beats. */
BeatGrid parseBeatList (const std::string& text, const std::string& source);

/** parseBeatList of a file's contents; throws ictus::Error when it cannot be read. */
BeatGrid readBeatFile (const std::string& path);

/** The grid as parseBeatList reads it: "TIME POSITION" per line (times to the millisecond), "TIME" without bars. */
std::string formatBeatList (const BeatGrid& grid);

/** The grid's beats (and bars) moved by `by` seconds, without those that then fall before `from`. */
BeatGrid shiftedBeats (const BeatGrid& grid, double by, double from);

} // namespace ictus
