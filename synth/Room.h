#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace ictus::synth
{

/** The crossovers of the room's three decay bands, in Hz: low below the first, mid between, high above the second. */
constexpr std::array<double, 2> roomCrossoverHz { 500.0, 4000.0 };

/** The acoustics of the room a clip was recorded in, drawn per clip (dry: no room, FluidSynth's reverb only). */
struct Room
{
    std::array<double, 3> rt60 {
        0, 0, 0
    };                     ///< seconds for the energy to fall by 60 dB, per band (low, mid, high); all 0 = dry
    double preDelayMs = 0; ///< from the direct sound to the first reflection and the onset of the tail
    double drrDb = 0;      ///< direct-to-reverberant energy ratio of a centred source
    int reflections = 0;   ///< early reflections per channel, 5-80 ms after the direct sound
    uint64_t seed = 0;     ///< seeds the reflections and the tails' noise

    /** True when no room is applied. */
    bool dry() const { return rt60[1] <= 0; }
};

/** Draws a room: dry in 20 % of clips, otherwise mid-band RT60 0.2-3 s (log-uniform), lows 1-1.4 times longer,
    highs 0.45-0.9 times as long, pre-delay growing with the RT60, DRR -6..+10 dB, 3-8 reflections. */
Room drawRoom (uint64_t seed);

/** A true-stereo impulse response: output c = input c * own[c] + the other input * cross[c]. own holds the direct
    sound (a unit impulse at lag 0, so the room delays nothing), the channel's early reflections and half its late
    tail; cross the other half of the tail (a diffuse field fed by both sides). The two tails are independent noise. */
struct RoomResponse
{
    int sampleRate = 44100;
    std::array<std::vector<float>, 2> own, cross;

    /** What channel c records of a centred source (both inputs an impulse): own[c] + cross[c]. */
    std::vector<float> centred (int c) const;
};

/** The room's impulse response at a sample rate: empty when the room is dry. Each tail is Gaussian noise split at
    roomCrossoverHz by 8th-order Linkwitz-Riley filters, each band decaying by 60 dB in its RT60 from the pre-delay on
    (rising over 10 ms), 1.5 times the longest RT60 long (-90 dB); the reflections take 1 / (1 + 2 RT60 mid) of the
    reverberant energy, the tail the rest, scaled to the drawn DRR. Throws ictus::Error on a bad rate, RT60 or
   pre-delay. */
RoomResponse roomResponse (const Room& room, int sampleRate);

/** Convolves stereo audio with the room in place (uniformly partitioned FFT convolution), keeping its length: what
    rings past the end is cut, as in a clip cut from a longer recording. Leaves the audio untouched when the room is
   dry. */
void applyRoom (std::vector<float>& left, std::vector<float>& right, const Room& room, int sampleRate);

/** The linear convolution of x with h (x.size() + h.size() - 1 samples; empty when either is), by uniformly
    partitioned FFT overlap-add with libavutil's real DFT (av_tx, as engine/audio's mel). */
std::vector<float> convolve (const std::vector<float>& x, const std::vector<float>& h);

} // namespace ictus::synth
