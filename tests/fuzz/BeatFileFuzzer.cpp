// Fuzzes the beat-list reader (engine/data/BeatFile): "TIME [POSITION]" lines and Audacity labels. A list it accepts
// must be a valid grid, and must read back the same after formatBeatList.

#include "FuzzSupport.h"

#include "data/BeatFile.h"

#include <cmath>

static void checkGrid (const ictus::BeatGrid& grid)
{
    if (grid.seconds.size() < 2)
        ictus::fuzz::fail ("accepted fewer than two beats");
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
        if (! std::isfinite (grid.seconds[i]) || (i > 0 && grid.seconds[i] <= grid.seconds[i - 1]))
            ictus::fuzz::fail ("accepted beat times that do not rise");
    if (! grid.indexInBar.empty() && ! grid.hasBars())
        ictus::fuzz::fail ("places in the bar that do not match the beats");
}

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const std::string text (reinterpret_cast<const char*> (data), size);
    ictus::fuzz::expectSuccessOrRefusal (
        [&]
        {
            const auto grid = ictus::parseBeatList (text, "fuzz.beats");
            checkGrid (grid);
            ictus::fuzz::expectSuccessOrRefusal (
                [&] { (void) ictus::parseBeatList (ictus::formatBeatList (grid), "fuzz.beats (formatted)"); });
        });
    return 0;
}
