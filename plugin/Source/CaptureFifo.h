#pragma once

#include "HostPosition.h"

#include <atomic>
#include <cstdint>
#include <vector>

namespace ictus
{

/** One captured block as it leaves the FIFO: where the host was, and how many mono samples follow. */
struct CaptureBlock
{
    HostPosition position;    ///< the host transport at the block's first sample
    int numSamples = 0;       ///< mono samples at position.sampleRate
    bool nonRealtime = false; ///< captured during an offline render
};

/** A single-producer single-consumer FIFO of mono audio blocks with their host positions.
    The audio thread pushes (no allocation, no lock); one background thread pops. */
class CaptureFifo
{
public:
    /** A FIFO holding up to sampleCapacity samples and blockCapacity blocks (both rounded up to powers of two). */
    explicit CaptureFifo (int sampleCapacity = 1 << 21, int blockCapacity = 1 << 16);

    /** The most samples one push may carry; longer blocks are split by the caller. */
    static constexpr int maxBlockSamples = 16384;

    /** Audio thread: mixes the channels to mono and appends them; false (nothing written) when full. */
    bool push (const HostPosition& position, const float* const* channels, int numChannels, int numSamples,
               bool nonRealtime) noexcept;

    /** Consumer: takes the oldest block into header and samples (resized here); false when empty. */
    bool pop (CaptureBlock& header, std::vector<float>& samples);

    /** Whether a block of numSamples fits now. */
    bool hasSpaceFor (int numSamples) const noexcept;

    /** Consumer: whether any block is waiting. */
    bool isEmpty() const noexcept { return blockRead.load() == blockWrite.load(); }

private:
    std::vector<float> samples;
    std::vector<CaptureBlock> blocks;
    std::uint64_t sampleMask, blockMask;
    std::atomic<std::uint64_t> sampleWrite { 0 }, sampleRead { 0 }, blockWrite { 0 }, blockRead { 0 };
};

} // namespace ictus
