#pragma once

#include "synth/Audio.h"
#include "synth/Score.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ictus::synth
{

/** The default General MIDI soundfont (Debian's fluid-soundfont-gm). */
inline const char* defaultSoundFont() { return "/usr/share/sounds/sf2/FluidR3_GM.sf2"; }

/** The room and recording chain drawn for one clip (stored in truth.json so a reader knows what was done). */
struct RenderChain
{
    double reverbRoom = 0.5, reverbDamp = 0.3, reverbWidth = 0.8, reverbLevel = 0.6;
    bool chorus = false;
    double lowShelfHz = 150, lowShelfDb = 0, peakHz = 1000, peakQ = 1, peakDb = 0, highShelfHz = 5000, highShelfDb = 0;
    double lowpassHz = 0, highpassHz = 0;   ///< 0 = off
    double noiseSnrDb = 0;                  ///< 0 = no background noise
    double noisePink = 0.5, noiseBrown = 0.2;
    double humDb = 0, humHz = 50;           ///< humDb 0 = no hum, else its level re the signal RMS (negative)
    double peakDbfs = -1;                   ///< final peak level
    double drive = 0;                       ///< soft-clip drive, 0 = clean
    uint64_t noiseSeed = 0;                 ///< seeds the background noise
};

/** Draws a recording chain at random (wide ranges of reverb, balance, EQ, level and noise). */
RenderChain drawRenderChain (uint64_t seed);

/** Renders the score offline with FluidSynth (no audio driver), then applies the recording chain.
    Returns exactly score.duration seconds at sampleRate. Throws ictus::Error when the soundfont cannot be loaded. */
StereoAudio renderScore (const Score& score, const RenderChain& chain, int sampleRate = 44100,
                         const std::string& soundFont = defaultSoundFont());

/** Applies the chain's EQ, filters, background noise, level and soft clipping in place. */
void applyRenderChain (StereoAudio& audio, const RenderChain& chain);

/** Writes 16-bit PCM WAV (stereo) atomically. */
void writeWav (const std::string& path, const StereoAudio& audio);

} // namespace ictus::synth
