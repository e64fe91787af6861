#pragma once

#include "CaptureFifo.h"
#include "CaptureTimeline.h"

#include <juce_core/juce_core.h>

#include <atomic>
#include <mutex>

namespace ictus
{

/** The background thread that drains the capture FIFO into the timeline and keeps the audio cache file. */
class CaptureWriter : private juce::Thread
{
public:
    /** A writer from fifo into timeline (not started). */
    CaptureWriter (CaptureFifo& fifo, CaptureTimeline& timeline);

    /** Stops the thread, saving the cache. */
    ~CaptureWriter() override;

    /** Starts draining. */
    void start();

    /** Stops draining, writes the cache file if the audio changed and evicts its folder after a save. */
    void stop();

    /** Wakes the thread now (used by the audio thread only in offline mode, where waiting is allowed). */
    void wake() { notify(); }

    /** Drains whatever is in the FIFO on the calling thread (for tests and shutdown). */
    void drain();

    /** Sets the cache file the captured audio is kept in (empty: none) and the size limit of its folder (0: none);
        the folder is evicted to the limit on this thread soon after, and after each save. */
    void setCache (const juce::File& file, std::int64_t folderLimitBytes);

    /** Evicts the cache folder to its limit now, on the calling thread (done by the thread; for tests). */
    void evictCache();

private:
    void run() override;
    void saveCacheIfIdle (bool force);

    CaptureFifo& fifo;
    CaptureTimeline& timeline;
    std::vector<float> buffer;
    CaptureBlock header;
    std::mutex drainLock, cacheLock;
    juce::File cacheFile;
    std::int64_t limitBytes = 0;
    std::atomic<bool> evictionDue { false };
    std::uint64_t savedRevision = 0, seenRevision = 0;
    juce::uint32 lastChangeMs = 0;
};

} // namespace ictus
