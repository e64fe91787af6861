#pragma once

#include "ictus/Types.h"

#include <juce_data_structures/juce_data_structures.h>

namespace ictus
{

/** Everything the plugin saves with the host project. Captured audio is not here: it lives in a cache file
    named after instanceId. */
struct PluginState
{
    static constexpr int currentVersion = 1;

    juce::ValueTree parameters; ///< the AudioProcessorValueTreeState's tree
    int editorWidth = 0;        ///< 0: default size
    int editorHeight = 0;
    juce::String modelId, modelHash, modelPath;
    juce::String instanceId; ///< names the captured-audio cache file
    Motion motion;           ///< the generated motion
    BeatGrid beats;          ///< the beats and bars that motion follows (empty when unknown; absent in older states)

    /** Serializes as: magic, version, payload size, FNV-1a 64 checksum, then the payload (a binary ValueTree). */
    juce::MemoryBlock write() const;

    /** Reads data written by write(); on corrupt, truncated or other-version data returns false with the reason
        in `error` and leaves `out` untouched. Never throws. */
    static bool read (const void* data, size_t size, PluginState& out, juce::String& error);
};

} // namespace ictus
