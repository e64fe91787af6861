#pragma once

#include <vector>

namespace ictus::synth
{

/** Stereo audio of one rendered clip. */
struct StereoAudio
{
    int sampleRate = 44100;
    std::vector<float> left, right;

    /** The channel mean, as a decoder's mono downmix (librosa's mono=True). */
    std::vector<float> mono() const;
};

} // namespace ictus::synth
