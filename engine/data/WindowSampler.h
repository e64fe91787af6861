#pragma once

#include "data/Dataset.h"

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace ictus
{

/** How an epoch's windows are chosen. */
enum class SamplingScheme
{
    allChunks, ///< contrastive / GAN reference: a fixed list of every whole window-length chunk (2 per 60 s clip at 30
               ///< s)
    randomChunk, ///< diffusion reference: one item per clip (len = number of folders), a uniformly random whole chunk
                 ///< of it
    randomStart  ///< Ictus default: floor(seconds / window) items per clip, each starting at a uniformly random motion
                 ///< frame
};

/** An aligned window: motion frames [start, start + frames) of a clip, mel frames [3 start, 3 (start + frames)). */
struct WindowRef
{
    int clip = 0;
    int start = 0; ///< first motion frame

    bool operator== (const WindowRef& o) const { return clip == o.clip && start == o.start; }
};

/** What the sampler draws. */
struct SamplerOptions
{
    double windowSeconds = 30.0; ///< window length; times 30 must be a whole number of frames
    SamplingScheme scheme = SamplingScheme::randomStart;
    bool shuffle = true; ///< shuffle the item order each epoch (reference: on for diffusion, off for contrastive)
    uint64_t seed = 0;
};

/** The motion frames of a window length in seconds; throws ictus::Error unless positive and a whole number of
    frames. */
int windowFramesFor (double seconds);

/**
 * The windows of every epoch, a pure function of (seed, epoch, index): the order and every random start come from
 * a counter-based generator, so they never depend on thread timing and a position needs no other RNG state.
 * Clips shorter than the window are left out (clipsTooShort()). Thread-safe.
 */
class WindowSampler
{
public:
    /** Builds the item list; throws ictus::Error when no clip is as long as the window. */
    WindowSampler (const ConductorDataset& dataset, SamplerOptions options);

    /** The window length in motion frames (30 per second; the mel window is 3 times as long). */
    int windowFrames() const { return frames; }

    /** The number of items in one epoch. */
    int64_t itemsPerEpoch() const { return int64_t (base.size()); }

    /** The index-th window of an epoch (index in [0, itemsPerEpoch())). */
    WindowRef item (int64_t epoch, int64_t index) const;

    /** count consecutive windows of an epoch from first. */
    std::vector<WindowRef> items (int64_t epoch, int64_t first, int64_t count) const;

    /** The number of clips left out because they are shorter than the window. */
    int clipsTooShort() const { return tooShort; }

    /** The options in use. */
    const SamplerOptions& options() const { return opts; }

private:
    struct BaseItem
    {
        int clip;
        int slot; ///< chunk index (allChunks) or item number within the clip (randomStart)
        int clipFrames;
    };

    std::shared_ptr<const std::vector<int64_t>> order (int64_t epoch) const;
    WindowRef resolve (const BaseItem& b, int64_t epoch, int64_t baseIndex) const;

    SamplerOptions opts;
    int frames = 0;
    int tooShort = 0;
    std::vector<BaseItem> base;
    mutable std::mutex cacheLock;
    mutable std::map<int64_t, std::shared_ptr<const std::vector<int64_t>>> orders;
};

/** A 64-bit hash of three counters (splitmix64 rounds): the engine's counter-based random source. */
uint64_t counterHash (uint64_t a, uint64_t b, uint64_t c);

/** A uniform integer in [0, n) from a 64-bit hash (n > 0). */
uint64_t boundedFromHash (uint64_t hash, uint64_t n);

} // namespace ictus
