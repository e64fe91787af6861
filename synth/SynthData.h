#pragma once

#include "synth/Conductor.h"
#include "synth/Render.h"
#include "synth/Score.h"

#include "ictus/Types.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ictus::synth
{

/** Progress of generateDataset, reported after each finished folder. */
struct SynthProgress
{
    int done = 0;       ///< folders finished so far
    int total = 0;      ///< folders to write
    std::string folder; ///< the folder just finished, e.g. "train/12"
    double elapsedSeconds = 0;
};

/** The Debian General MIDI soundfonts drawn from by default: FluidR3_GM.sf2 (fluid-soundfont-gm), TimGM6mb.sf2
    (timgm6mb-soundfont), MuseScore_General_Full.sf3 (musescore-general-soundfont). */
const std::vector<std::string>& knownSoundFonts();

/** Those of knownSoundFonts() that exist on this machine, in that order. */
std::vector<std::string> defaultSoundFonts();

/** The soundfont of one clip, drawn from its seed among the list: the same seed and list give the same one.
    Throws ictus::Error on an empty list. */
const std::string& chooseSoundFont (uint64_t seed, const std::vector<std::string>& soundFonts);

/** What `ictus synth-data` asks for. */
struct SynthOptions
{
    std::string outDir;     ///< dataset root; train/ val/ test/ are created inside
    double hours = 1.0;     ///< total length; one folder per minute, split 90/5/5 like ConductorMotion100
    uint64_t seed = 0;      ///< the whole dataset is a function of this seed (not of threads)
    int threads = 0;        ///< worker threads; 0 = all cores
    bool keepAudio = false; ///< also write audio.wav (the rendered stereo mix) per folder
    std::vector<std::string> soundFonts = defaultSoundFonts(); ///< General MIDI .sf2/.sf3; one drawn per clip
    int renderRate = 44100; ///< FluidSynth's rate; the mel path resamples to 22050 Hz as for real audio
    std::function<void (const SynthProgress&)> progress; ///< optional; called from worker threads, one at a time
};

/** What generateDataset wrote. */
struct SynthSummary
{
    int train = 0, val = 0, test = 0;
    double seconds = 0; ///< wall time
};

/** Everything generated for one 60-s folder. */
struct SynthClip
{
    Score score;
    RenderChain chain;
    ConductorStyle style;
    std::string soundFont; ///< the soundfont it was rendered with
    StereoAudio audio;
    MelFrames mel; ///< (5400, 128) from the audio pipeline of engine/audio
    Motion motion; ///< (1800, 13, 2)
};

/** Folder counts for a number of hours: {train, val, test}, 60 folders per hour, 5 % each for val and test. */
std::array<int, 3> splitCounts (double hours);

/** The seed of one folder, derived from the dataset seed, the split name and the folder index. */
uint64_t clipSeed (uint64_t seed, const std::string& split, int index);

/** Composes, renders (with a soundfont chosen by chooseSoundFont), computes the mel and conducts one clip of
    `seconds` (60 in the dataset). */
SynthClip generateClip (uint64_t seed, double seconds = 60.0, int renderRate = 44100,
                        const std::vector<std::string>& soundFonts = defaultSoundFonts());

/** Writes mel.npy, motion.npy, truth.json (and audio.wav when keepAudio) into folder (created if needed). */
void writeClip (const SynthClip& clip, const std::string& folder, bool keepAudio);

/** Generates a whole dataset in ConductorMotion100's layout, in parallel. Throws ictus::Error on bad options. */
SynthSummary generateDataset (const SynthOptions& options);

} // namespace ictus::synth
