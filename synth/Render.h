#pragma once

#include "synth/Audio.h"
#include "synth/Codec.h"
#include "synth/Mastering.h"
#include "synth/Room.h"
#include "synth/Score.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ictus::synth
{

/** The default General MIDI soundfont (Debian's fluid-soundfont-gm). */
inline const char* defaultSoundFont()
{
    return "/usr/share/sounds/sf2/FluidR3_GM.sf2";
}

/** The room and recording chain drawn for one clip (stored in truth.json so a reader knows what was done). */
struct RenderChain
{
    double reverbRoom = 0.5, reverbDamp = 0.3, reverbWidth = 0.8, reverbLevel = 0.6;
    bool chorus = false;
    double lowShelfHz = 150, lowShelfDb = 0, peakHz = 1000, peakQ = 1, peakDb = 0, highShelfHz = 5000, highShelfDb = 0;
    double lowpassHz = 0, highpassHz = 0; ///< 0 = off
    double noiseSnrDb = 0;                ///< 0 = no background noise
    double noisePink = 0.5, noiseBrown = 0.2;
    double humDb = 0, humHz = 50;        ///< humDb 0 = no hum, else its level re the signal RMS (negative)
    double peakDbfs = -1;                ///< final peak level
    double drive = 0;                    ///< soft-clip drive, 0 = clean
    uint64_t noiseSeed = 0;              ///< seeds the background noise
    Room room;                           ///< the recording room, convolved after FluidSynth (its reverb is off then)
    Mastering mastering;                 ///< compressor, limiter, loudness after the EQ and noise
    double ensembleSpreadMs = 0;         ///< standard deviation of the channels' timing offsets (0 = all on time)
    double noteJitterMs = 0;             ///< standard deviation of each note-on's and note-off's own deviation
    uint64_t timingSeed = 0;             ///< seeds the offsets and the jitter
    LossyCodec codec = LossyCodec::none; ///< the lossy round trip the finished clip passes through last
    int codecKbps = 0;                   ///< its bit rate

    /** True when FluidSynth's own reverb is on (only in clips without a room). */
    bool fluidReverb() const { return room.dry(); }
};

/** Draws a recording chain at random (wide ranges of reverb, balance, EQ, level and noise; a room; mastering; the
    ensemble's timing: 90 % of clips spread 10-40 ms across channels, with 1-6 ms of jitter per note; a lossy codec in
    25 %: MP3 or AAC at 48-256 kbit/s, log-uniform). */
RenderChain drawRenderChain (uint64_t seed);

/** Each instrument's timing offset in seconds (in score.instruments' order): drawn from the chain's timingSeed, with
    zero mean and a standard deviation of exactly ensembleSpreadMs over the instruments (all 0 when it is 0). */
std::vector<double> ensembleOffsets (const Score& score, const RenderChain& chain);

/** The notes as the ensemble plays them: each moved by its channel's offset plus its own jitter at the start and at
    the end (at least 30 ms long). The score itself, and so the truth's beats, is not changed. */
std::vector<Note> performedNotes (const Score& score, const RenderChain& chain);

/** Renders the performed notes (performedNotes) offline with FluidSynth (no audio driver), convolves the room over
    the whole render (before the clip is cut from it), then applies the recording chain.
    Returns exactly score.duration seconds at sampleRate. Throws ictus::Error when the soundfont cannot be loaded. */
StereoAudio renderScore (const Score& score, const RenderChain& chain, int sampleRate = 44100,
                         const std::string& soundFont = defaultSoundFont());

/** Applies the chain's EQ, filters, background noise, then its mastering and level (the loudness target when drawn,
    else the peak level and soft clipping), then its lossy codec, in place. */
void applyRenderChain (StereoAudio& audio, const RenderChain& chain);

/** Writes 16-bit PCM WAV (stereo) atomically. */
void writeWav (const std::string& path, const StereoAudio& audio);

} // namespace ictus::synth
