#pragma once

#include "core/Npy.h"
#include "ictus/Types.h"

#include <filesystem>
#include <string>
#include <vector>

/** Tiny ConductorMotion100-layout folders written by the tests, with values that say where they came from. */
namespace ictus::test
{

/** The mel value the fixtures store at (clip, mel frame, bin): exact in float32 for clips < 100 and 100 s. */
inline float melValue (int clip, int frame, int bin)
{
    return float (clip * 10000 + frame) + float (bin) / 128.0f;
}

/** The motion value the fixtures store at (clip, motion frame, joint, axis). */
inline float motionValue (int clip, int frame, int joint, int axis)
{
    return float (clip * 10000 + frame) + float (joint * 2 + axis) / 32.0f;
}

/** Writes <folder>/mel.npy (90 s, 128) and <folder>/motion.npy (30 s, 13, 2) with the values above. */
inline void writeClip (const std::string& folder, int clip, int seconds)
{
    std::filesystem::create_directories (folder);
    const int motionFrames = seconds * layout::motionFps, melFrames = seconds * layout::melFps;
    std::vector<float> mel (std::size_t (melFrames) * layout::melBins);
    for (int f = 0; f < melFrames; ++f)
        for (int b = 0; b < layout::melBins; ++b)
            mel[std::size_t (f) * layout::melBins + std::size_t (b)] = melValue (clip, f, b);
    std::vector<float> motion (std::size_t (motionFrames) * layout::joints * 2);
    for (int f = 0; f < motionFrames; ++f)
        for (int j = 0; j < layout::joints; ++j)
            for (int a = 0; a < 2; ++a)
                motion[(std::size_t (f) * layout::joints + std::size_t (j)) * 2 + std::size_t (a)] =
                    motionValue (clip, f, j, a);
    writeNpy (folder + "/mel.npy", mel.data(), { melFrames, layout::melBins });
    writeNpy (folder + "/motion.npy", motion.data(), { motionFrames, layout::joints, 2 });
}

/** Writes <root>/<split>/<k> for k = 0.. with the given lengths in seconds; clip ids are the folder numbers. */
inline void writeSplit (const std::string& root, const std::string& split, const std::vector<int>& seconds)
{
    for (std::size_t k = 0; k < seconds.size(); ++k)
        writeClip (root + "/" + split + "/" + std::to_string (k), int (k), seconds[k]);
}

} // namespace ictus::test
