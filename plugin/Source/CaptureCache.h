#pragma once

#include <juce_core/juce_core.h>

#include <cstdint>

namespace ictus
{

/** The folder of captured-audio caches (capture-<instance id>.bin), its size limit and its least-recently-used
    eviction, which never removes the cache of an open instance: each open instance holds a Lease on its cache (an
    advisory flock() on capture-<id>.lock, seen by every process; an in-process registry where flock() is absent).
    Nothing here throws or runs on the audio thread. */
class CaptureCache
{
public:
    /** 2 GiB: about 6.8 hours of captured audio (mono float at 22.05 kHz, 318 MB an hour, the most one instance
        keeps). */
    static constexpr std::int64_t defaultLimitBytes = std::int64_t (2048) << 20;

    /** The folder: $ICTUS_CACHE_DIR, else $XDG_CACHE_HOME/ictus or ~/.cache/ictus. */
    static juce::File folder();

    /** The cache file of an instance in a folder: capture-<instanceId>.bin, any character but a letter or digit as
        '-'. */
    static juce::File fileFor (const juce::File& folder, const juce::String& instanceId);

    /** The size limit $ICTUS_CACHE_LIMIT_MB asks for (see parseLimit); problem says why a bad value was refused. */
    static std::int64_t limitFromEnvironment (juce::String& problem);

    /** The limit in bytes a text asks for, in MiB (0: no limit; unset or empty: the default); a value that is not
        a whole number of MiB gives the default and a message that says so. */
    static std::int64_t parseLimit (const juce::String& text, juce::String& problem);

    /** Marks a cache as used now (its last-modified time), so that loading it counts for eviction. */
    static void touch (const juce::File& cacheFile);

    /** Removes the least recently used (last modified) capture files of a folder, never one whose lease is held,
        until they fit in limitBytes (0: no limit), and the lock files nobody holds; returns the capture files
        removed. */
    static juce::Array<juce::File> evict (const juce::File& folder, std::int64_t limitBytes);

    /** Whether any instance, in this process or another, holds a lease on a cache file. */
    static bool isLeased (const juce::File& cacheFile);

    /** Marks one instance's cache as open for as long as it lives; movable, not copyable. */
    class Lease
    {
    public:
        /** No lease. */
        Lease() = default;

        /** Takes a lease on a cache file (creating its folder); isHeld() says whether it could. */
        explicit Lease (const juce::File& cacheFile);

        /** Gives the lease back, removing the lock file when nobody else holds it. */
        ~Lease();

        /** Takes over another lease. */
        Lease (Lease&& other) noexcept;

        /** Gives this lease back and takes over another. */
        Lease& operator= (Lease&& other) noexcept;

        /** Whether the lease is held. */
        bool isHeld() const { return held; }

        /** The cache file leased (empty when none). */
        const juce::File& file() const { return cache; }

    private:
        void release();

        juce::File cache;
        int handle = -1;
        bool held = false;

        JUCE_DECLARE_NON_COPYABLE (Lease)
    };
};

} // namespace ictus
