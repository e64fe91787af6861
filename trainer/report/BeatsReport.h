#pragma once

#include "ictus/Types.h"

#include <string>
#include <vector>

namespace ictus::cli
{

/** One HTML page (inline SVG, no scripts) drawing beats over a recording: its waveform's envelope, every beat a line
    (downbeats dark, numbered by bar), and the tempo between beats below it. `samples` are the excerpt's mono samples
    at `sampleRate`, `start` the excerpt's start in the file (beats are in the file's seconds). Atomic. */
void writeBeatsPage (const std::string& path, const std::string& title, const std::vector<float>& samples,
                     int sampleRate, double start, const BeatGrid& grid);

} // namespace ictus::cli
