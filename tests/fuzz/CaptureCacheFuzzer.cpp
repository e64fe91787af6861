// Fuzzes the plugin's capture cache file (CaptureTimeline::load: the audio, its coverage and the host's tempo map in
// the trailer), as a processor reads it when a project is reopened. What it accepts must be usable: a length within
// the hour, beats that rise.

#include "FuzzSupport.h"

#include "CaptureTimeline.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const juce::File file (ictus::fuzz::writeScratch (data, size, ".capture.bin"));
    ictus::CaptureTimeline timeline;
    if (! timeline.load (file))
        return 0;
    const auto end = timeline.end();
    if (end < 0 || end > ictus::CaptureTimeline::maxSamples)
        ictus::fuzz::fail ("a loaded cache ends at sample " + std::to_string (end));
    const auto seconds = double (end) / ictus::CaptureTimeline::rate;
    const auto beats = timeline.hostBeats (0.0, seconds + 1.0);
    for (std::size_t i = 1; i < beats.seconds.size(); ++i)
        if (! (beats.seconds[i] > beats.seconds[i - 1]))
            ictus::fuzz::fail ("the restored tempo map gives beats that do not rise");
    std::vector<float> lows (64), highs (64);
    timeline.overview (0.0, seconds, lows, highs);
    (void) timeline.copy (0, std::min<std::int64_t> (end, 4096));
    const auto saved = juce::File (ictus::fuzz::scratchPath (".capture-again.bin"));
    if (! timeline.save (saved))
        ictus::fuzz::fail ("a loaded cache could not be saved again");
    ictus::CaptureTimeline again;
    if (! again.load (saved) || again.end() != end)
        ictus::fuzz::fail ("a saved cache does not load back with its length");
    return 0;
}
