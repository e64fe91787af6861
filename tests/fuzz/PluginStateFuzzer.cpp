// Fuzzes what a host gives back from a saved project: setStateInformation on a real processor (PluginState's
// header, checksum and ValueTree, then the parameters, motion, beats, model path and instance id applied; the
// processor's generators are procedural, so that a model path is taken but nothing is loaded from it). Whatever it
// is given, the processor must keep its capture cache inside the cache folder and save a state it can read back.
// An input whose first byte is odd is taken as the ValueTree payload and given a valid header and checksum.

#include "FuzzSupport.h"

#include "PluginProcessor.h"
#include "PluginState.h"
#include "ProceduralGenerator.h"

#include <juce_events/juce_events.h>

#include <memory>

namespace
{

juce::MemoryBlock withValidHeader (const std::uint8_t* payload, std::size_t size)
{
    juce::uint64 h = 14695981039346656037ull; // FNV-1a, as PluginState writes its checksum
    for (std::size_t i = 0; i < size; ++i)
        h = (h ^ payload[i]) * 1099511628211ull;
    juce::MemoryOutputStream out;
    out.writeInt (0x53544349); // "ICTS"
    out.writeInt (ictus::PluginState::currentVersion);
    out.writeInt64 ((juce::int64) size);
    out.writeInt64 ((juce::int64) h);
    out.write (payload, size);
    return out.getMemoryBlock();
}

juce::ScopedJuceInitialiser_GUI* juceRuntime =
    nullptr; // never destroyed: JUCE's shutdown at exit ran after its own statics
std::unique_ptr<ictus::IctusProcessor> processor;

} // namespace

extern "C" int LLVMFuzzerInitialize (int*, char***)
{
    juceRuntime = new juce::ScopedJuceInitialiser_GUI();
    const auto cache = juce::File (ictus::fuzz::scratchPath ("-plugin-cache"));
    cache.createDirectory();
    setenv ("ICTUS_CACHE_DIR", cache.getFullPathName().toRawUTF8(), 1); // never the user's cache
    setenv ("ICTUS_DEFAULT_MODEL", "/nonexistent/ictus-fuzz.ictus", 1); // the procedural conductor: no model to load
    // One processor, as a host calls setStateInformation on a live one. A model path in a state gets the procedural
    // conductor instead of a model load (CheckpointFuzzer fuzzes model files; here a mutated path could name anything).
    processor = std::make_unique<ictus::IctusProcessor> ([] (const std::string&)
                                                         { return std::make_unique<ictus::ProceduralGenerator>(); },
                                                         std::make_unique<ictus::ProceduralGenerator>());
    std::atexit ([] { processor.reset(); });
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const auto state =
        size > 0 && (data[0] & 1) != 0 ? withValidHeader (data + 1, size - 1) : juce::MemoryBlock (data, size);
    processor->setStateInformation (state.getData(), int (state.getSize()));
    const auto cache = processor->cacheFile();
    if (cache.getParentDirectory() != ictus::IctusProcessor::cacheFolder())
        ictus::fuzz::fail ("a restored state put the capture cache outside the cache folder: "
                           + cache.getFullPathName().toStdString());
    juce::MemoryBlock saved;
    processor->getStateInformation (saved);
    ictus::PluginState again;
    juce::String error;
    if (! ictus::PluginState::read (saved.getData(), saved.getSize(), again, error))
        ictus::fuzz::fail ("the processor saved a state it cannot read: " + error.toStdString());
    return 0;
}
