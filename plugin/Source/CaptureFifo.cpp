#include "CaptureFifo.h"

#include <algorithm>

namespace ictus
{

static std::uint64_t powerOfTwoAtLeast (int n)
{
    std::uint64_t p = 1;
    while (p < std::uint64_t (std::max (n, 2)))
        p <<= 1;
    return p;
}

CaptureFifo::CaptureFifo (int sampleCapacity, int blockCapacity)
    : samples (powerOfTwoAtLeast (std::max (sampleCapacity, 2 * maxBlockSamples))),
      blocks (powerOfTwoAtLeast (blockCapacity)), sampleMask (samples.size() - 1), blockMask (blocks.size() - 1)
{
}

bool CaptureFifo::hasSpaceFor (int numSamples) const noexcept
{
    const auto usedSamples = sampleWrite.load (std::memory_order_relaxed) - sampleRead.load (std::memory_order_acquire);
    const auto usedBlocks = blockWrite.load (std::memory_order_relaxed) - blockRead.load (std::memory_order_acquire);
    return usedSamples + std::uint64_t (numSamples) <= samples.size() && usedBlocks < blocks.size();
}

bool CaptureFifo::push (const HostPosition& position, const float* const* channels, int numChannels, int numSamples,
                        bool nonRealtime) noexcept
{
    if (numSamples <= 0 || numSamples > maxBlockSamples || ! hasSpaceFor (numSamples))
        return false;
    const auto start = sampleWrite.load (std::memory_order_relaxed);
    const float gain = numChannels > 0 ? 1.0f / float (numChannels) : 0.0f;
    for (int i = 0; i < numSamples; ++i)
    {
        float sum = 0.0f;
        for (int c = 0; c < numChannels; ++c)
            sum += channels[c][i];
        samples[(start + std::uint64_t (i)) & sampleMask] = sum * gain;
    }
    const auto b = blockWrite.load (std::memory_order_relaxed);
    blocks[b & blockMask] = CaptureBlock { position, numSamples, nonRealtime };
    sampleWrite.store (start + std::uint64_t (numSamples), std::memory_order_release);
    blockWrite.store (b + 1, std::memory_order_release);
    return true;
}

bool CaptureFifo::pop (CaptureBlock& header, std::vector<float>& out)
{
    const auto b = blockRead.load (std::memory_order_relaxed);
    if (b == blockWrite.load (std::memory_order_acquire))
        return false;
    header = blocks[b & blockMask];
    out.resize (std::size_t (header.numSamples));
    const auto start = sampleRead.load (std::memory_order_relaxed);
    for (int i = 0; i < header.numSamples; ++i)
        out[std::size_t (i)] = samples[(start + std::uint64_t (i)) & sampleMask];
    sampleRead.store (start + std::uint64_t (header.numSamples), std::memory_order_release);
    blockRead.store (b + 1, std::memory_order_release);
    return true;
}

} // namespace ictus
