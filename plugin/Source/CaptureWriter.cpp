#include "CaptureWriter.h"

namespace ictus
{

CaptureWriter::CaptureWriter (CaptureFifo& f, CaptureTimeline& t) : juce::Thread ("Ictus capture"), fifo (f), timeline (t)
{
    buffer.reserve (CaptureFifo::maxBlockSamples);
}

CaptureWriter::~CaptureWriter()
{
    stop();
}

void CaptureWriter::start()
{
    if (! isThreadRunning())
        startThread (juce::Thread::Priority::normal);
}

void CaptureWriter::stop()
{
    stopThread (4000);
    drain();
    saveCacheIfIdle (true);
}

void CaptureWriter::drain()
{
    std::lock_guard<std::mutex> guard (drainLock);
    while (fifo.pop (header, buffer))
        timeline.file (header, buffer.data());
}

void CaptureWriter::setCacheFile (const juce::File& file)
{
    std::lock_guard<std::mutex> guard (cacheLock);
    cacheFile = file;
    savedRevision = timeline.revision();
}

void CaptureWriter::saveCacheIfIdle (bool force)
{
    const auto revision = timeline.revision();
    const auto now = juce::Time::getMillisecondCounter();
    if (revision != seenRevision)
        seenRevision = revision, lastChangeMs = now;
    std::lock_guard<std::mutex> guard (cacheLock);
    if (cacheFile == juce::File() || revision == savedRevision || timeline.end() == 0)
        return;
    if (force || now - lastChangeMs > 3000)
        if (timeline.save (cacheFile))
            savedRevision = revision;
}

void CaptureWriter::run()
{
    while (! threadShouldExit())
    {
        const bool hadWork = ! fifo.isEmpty();
        drain();
        saveCacheIfIdle (false);
        if (! hadWork)
            wait (2);
    }
}

} // namespace ictus
