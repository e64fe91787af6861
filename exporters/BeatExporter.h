#pragma once

#include "ictus/Types.h"

#include <cstdint>
#include <string>
#include <vector>

// The beats a model follows (or a user gave) as files other software reads: the --beats text format, Audacity
// labels, and a Standard MIDI File tempo map that puts a recording on a DAW's grid.

namespace ictus
{

/** Audacity's label format, one point label per beat: "START<tab>END<tab>LABEL" with START = END = the beat's time
    and LABEL its 1-based place in the bar (empty without bars); parseBeatList reads it back. */
std::string audacityLabels (const BeatGrid& grid);

/**
    A Standard MIDI File (format 0, 480 ticks a quarter) whose quarter notes fall on the beats: a tempo event at
    every beat lasting until the next (cumulatively rounded, so the n-th beat's time is exact to a microsecond), a
    time signature n/4 at every bar whose number of beats differs from the bar before (n/4 of the remaining beats for
    a first bar entered part way; 4/4 throughout without bars), and a lead-in before the first beat of as many
    quarters (each at most 2 s) as reach it, so that tick 0 is the audio's start. Throws ictus::Error for fewer than
    two beats, times that do not rise, or a gap of more than 16 s (the longest quarter MIDI can say).
*/
std::vector<uint8_t> tempoMapMidi (const BeatGrid& grid);

/** The files of a grid beside `stem`: stem.beats.txt (formatBeatList), stem.labels.txt (audacityLabels) and
    stem.tempo.mid (tempoMapMidi), each written atomically; returns their paths. */
std::vector<std::string> exportBeats (const std::string& stem, const BeatGrid& grid, const std::string& header = {});

} // namespace ictus
