#include "StandalonePlayer.h"

#include <juce_audio_formats/juce_audio_formats.h>

#include <thread>

namespace ictus
{

StandalonePlayer::~StandalonePlayer()
{
    delete current.exchange (nullptr);
}

double StandalonePlayer::positionSeconds() const
{
    const double r = rate.load();
    return r > 0.0 ? double (position.load()) / r : 0.0;
}

void StandalonePlayer::seek (double seconds)
{
    const double r = rate.load();
    position = (std::int64_t) std::llround (juce::jlimit (0.0, length.load(), seconds) * r);
}

static juce::AudioBuffer<float> resampled (const juce::AudioBuffer<float>& in, double ratio)
{
    if (std::abs (ratio - 1.0) < 1.0e-9)
        return in;
    const int outLength = int (double (in.getNumSamples()) / ratio);
    juce::AudioBuffer<float> out (in.getNumChannels(), outLength);
    for (int c = 0; c < in.getNumChannels(); ++c)
    {
        juce::LagrangeInterpolator interpolator;
        interpolator.process (ratio, in.getReadPointer (c), out.getWritePointer (c), outLength, in.getNumSamples(), 0);
    }
    return out;
}

juce::String StandalonePlayer::load (const juce::File& file, double deviceRate)
{
    std::lock_guard<std::mutex> guard (loadLock);
    juce::AudioFormatManager formats;
    formats.registerBasicFormats();
    std::unique_ptr<juce::AudioFormatReader> reader (formats.createReaderFor (file));
    if (reader == nullptr)
        return file.getFullPathName() + ": not an audio file this build can read (WAV, AIFF, FLAC, Ogg Vorbis)";
    if (reader->lengthInSamples <= 0 || reader->lengthInSamples > (juce::int64) reader->sampleRate * 3600)
        return file.getFullPathName() + ": length must be between 0 and 1 hour";
    juce::AudioBuffer<float> audio ((int) juce::jlimit (1u, 2u, reader->numChannels), (int) reader->lengthInSamples);
    reader->read (&audio, 0, audio.getNumSamples(), 0, true, audio.getNumChannels() > 1);
    const double targetRate = deviceRate > 0.0 ? deviceRate : reader->sampleRate;
    auto track = std::make_unique<Track>();
    track->audio = resampled (audio, reader->sampleRate / targetRate);
    track->rate = targetRate;
    playing = false;
    position = 0;
    rate = targetRate;
    length = track->audio.getNumSamples() / targetRate;
    std::unique_ptr<Track> old (current.exchange (track.release()));
    while (inUse.load())
        std::this_thread::yield();
    return {};
}

bool StandalonePlayer::render (juce::AudioBuffer<float>& buffer, HostPosition& pos) noexcept
{
    inUse = true;
    Track* track = current.load();
    const bool active = track != nullptr && playing.load();
    if (active)
    {
        const auto start = position.load();
        const int total = track->audio.getNumSamples();
        const int n = buffer.getNumSamples();
        for (int c = 0; c < buffer.getNumChannels(); ++c)
        {
            const float* src = track->audio.getReadPointer (juce::jmin (c, track->audio.getNumChannels() - 1));
            float* dst = buffer.getWritePointer (c);
            for (int i = 0; i < n; ++i)
                dst[i] = start + i < total ? src[start + i] : 0.0f;
        }
        pos = HostPosition {};
        pos.sampleRate = track->rate;
        pos.timeInSamples = start;
        pos.hasTime = pos.playing = true;
        position = start + n;
        if (start + n >= total)
            playing = false;
    }
    inUse = false;
    return active;
}

} // namespace ictus
