#pragma once

#include "synth/Audio.h"

namespace ictus::synth
{

/** A lossy codec a clip may pass through last, as a distributed copy of a recording does. */
enum class LossyCodec
{
    none,
    mp3,
    aac
};

/** The codec's name in truth.json: "none", "mp3" (LAME through libavcodec) or "aac" (libavcodec's own encoder). */
const char* codecName (LossyCodec codec);

/** Encodes the audio with the codec at a bit rate and decodes it back in place: the same length, aligned with the
    input (the encoder's priming, AVCodecContext::initial_padding, removed: by the decoder where the packets mark it,
    as LAME's do, else here), clipped to [-1, 1] as 16-bit output would be. A rate the codec lacks goes through
    48 kHz and back; MP3 below 32 kHz is held to 160 kbit/s. LossyCodec::none leaves it untouched. Throws
    ictus::Error when FFmpeg lacks the encoder. */
void lossyRoundTrip (StereoAudio& audio, LossyCodec codec, int kbps);

} // namespace ictus::synth
