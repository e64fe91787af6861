#include "HostPosition.h"

#include <juce_audio_basics/juce_audio_basics.h>

namespace ictus
{

double HostPosition::seconds() const noexcept
{
    if (hasTime && sampleRate > 0.0)
        return double (timeInSamples) / sampleRate;
    if (hasPpq && hasBpm && bpm > 0.0)
        return ppq * 60.0 / bpm;
    return -1.0;
}

static void readTime (HostPosition& p, const juce::AudioPlayHead::PositionInfo& info) noexcept
{
    if (auto samples = info.getTimeInSamples())
    {
        p.timeInSamples = *samples;
        p.hasTime = true;
    }
    else if (auto secs = info.getTimeInSeconds())
    {
        p.timeInSamples = (std::int64_t) std::llround (*secs * p.sampleRate);
        p.hasTime = true;
    }
}

static void readMusicalTime (HostPosition& p, const juce::AudioPlayHead::PositionInfo& info) noexcept
{
    if (auto ppq = info.getPpqPosition())
        p.ppq = *ppq, p.hasPpq = true;
    if (auto bpm = info.getBpm(); bpm && *bpm > 0.0 && std::isfinite (*bpm))
        p.bpm = *bpm, p.hasBpm = true;
    if (auto sig = info.getTimeSignature(); sig && sig->numerator > 0 && sig->denominator > 0)
        p.timeSigNumerator = sig->numerator, p.timeSigDenominator = sig->denominator, p.hasTimeSignature = true;
    if (auto bar = info.getPpqPositionOfLastBarStart())
        p.barStartPpq = *bar, p.hasBarStart = true;
    if (auto loop = info.getLoopPoints())
        p.loopStartPpq = loop->ppqStart, p.loopEndPpq = loop->ppqEnd, p.hasLoop = true;
}

HostPosition HostPosition::read (juce::AudioPlayHead* playHead, double sampleRate) noexcept
{
    HostPosition p;
    p.sampleRate = sampleRate;
    if (playHead == nullptr)
        return p;
    auto info = playHead->getPosition();
    if (! info.hasValue())
        return p;
    readTime (p, *info);
    readMusicalTime (p, *info);
    p.playing = info->getIsPlaying();
    p.looping = info->getIsLooping();
    return p;
}

} // namespace ictus
