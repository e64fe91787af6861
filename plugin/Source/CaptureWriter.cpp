#include "CaptureWriter.h"

#include "CaptureCache.h"

namespace ictus
{

CaptureWriter::CaptureWriter (CaptureFifo& f, CaptureTimeline& t)
    : juce::Thread ("Ictus capture"), fifo (f), timeline (t)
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
    if (evictionDue.exchange (false))
        evictCache();
}

void CaptureWriter::drain()
{
    std::lock_guard<std::mutex> guard (drainLock);
    while (fifo.pop (header, buffer))
        timeline.file (header, buffer.data());
}

void CaptureWriter::setCache (const juce::File& file, std::int64_t folderLimitBytes)
{
    {
        std::lock_guard<std::mutex> guard (cacheLock);
        cacheFile = file;
        limitBytes = folderLimitBytes;
        savedRevision = timeline.revision();
    }
    evictionDue = true;
    notify();
}

void CaptureWriter::evictCache()
{
    juce::File file;
    std::int64_t limit = 0;
    {
        std::lock_guard<std::mutex> guard (cacheLock);
        file = cacheFile;
        limit = limitBytes;
    }
    try
    {
        if (file != juce::File())
            CaptureCache::evict (file.getParentDirectory(), limit);
    }
    catch (...) // out of memory listing the folder: the cache stays as it is until the next save
    {
    }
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
            savedRevision = revision, evictionDue = true;
}

void CaptureWriter::run()
{
    while (! threadShouldExit())
    {
        const bool hadWork = ! fifo.isEmpty();
        drain();
        saveCacheIfIdle (false);
        if (evictionDue.exchange (false))
            evictCache();
        if (! hadWork)
            wait (2);
    }
}

} // namespace ictus
