#include "data/WindowSampler.h"
#include "ictus/Error.h"
#include "core/Format.h"

#include <cmath>
#include <numeric>

namespace ictus
{

namespace
{
uint64_t splitmix (uint64_t x)
{
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

constexpr uint64_t orderStream = 0x6f72646572ull; // "order"
constexpr uint64_t startStream = 0x7374617274ull; // "start"
} // namespace

uint64_t counterHash (uint64_t a, uint64_t b, uint64_t c)
{
    return splitmix (splitmix (splitmix (a) ^ b) ^ c);
}

uint64_t boundedFromHash (uint64_t hash, uint64_t n)
{
    return uint64_t ((static_cast<unsigned __int128> (hash) * n) >> 64);
}

int windowFramesFor (double seconds)
{
    const double f = seconds * layout::motionFps;
    if (! (seconds > 0.0) || std::fabs (f - std::round (f)) > 1e-6)
        throw Error ("window length must be a positive number of seconds that is a whole number of 30 fps frames, got "
                     + std::to_string (seconds));
    return int (std::lround (f));
}

WindowSampler::WindowSampler (const ConductorDataset& dataset, SamplerOptions options)
    : opts (options), frames (windowFramesFor (options.windowSeconds))
{
    for (int c = 0; c < dataset.size(); ++c)
    {
        const int clipFrames = dataset.clip (c).motionFrames;
        const int chunks = clipFrames / frames;
        if (chunks == 0)
            ++tooShort;
        const int slots = opts.scheme == SamplingScheme::randomChunk ? std::min (chunks, 1) : chunks;
        for (int s = 0; s < slots; ++s)
            base.push_back ({ c, s, clipFrames });
    }
    if (base.empty())
        throw Error (dataset.folder(), "no clip is as long as the window",
                     formatNumber (options.windowSeconds) + " s or more",
                     "all " + std::to_string (dataset.size()) + " clips shorter");
}

std::shared_ptr<const std::vector<int64_t>> WindowSampler::order (int64_t epoch) const
{
    std::lock_guard<std::mutex> lock (cacheLock);
    if (auto found = orders.find (epoch); found != orders.end())
        return found->second;
    auto perm = std::make_shared<std::vector<int64_t>> (base.size());
    std::iota (perm->begin(), perm->end(), int64_t (0));
    if (opts.shuffle)
        for (std::size_t i = perm->size(); i > 1; --i)
        {
            const auto j = boundedFromHash (counterHash (opts.seed ^ orderStream, uint64_t (epoch), i), i);
            std::swap ((*perm)[i - 1], (*perm)[j]);
        }
    if (orders.size() >= 3)
        orders.erase (orders.begin());
    orders[epoch] = perm;
    return perm;
}

WindowRef WindowSampler::resolve (const BaseItem& b, int64_t epoch, int64_t baseIndex) const
{
    if (opts.scheme == SamplingScheme::allChunks)
        return { b.clip, b.slot * frames };
    const auto h = counterHash (opts.seed ^ startStream, uint64_t (epoch), uint64_t (baseIndex));
    if (opts.scheme == SamplingScheme::randomChunk)
        return { b.clip, int (boundedFromHash (h, uint64_t (b.clipFrames / frames))) * frames };
    return { b.clip, int (boundedFromHash (h, uint64_t (b.clipFrames - frames + 1))) };
}

WindowRef WindowSampler::item (int64_t epoch, int64_t index) const
{
    check (index >= 0 && index < itemsPerEpoch(), "sampler item " + std::to_string (index) + " out of range");
    const auto baseIndex = (*order (epoch))[std::size_t (index)];
    return resolve (base[std::size_t (baseIndex)], epoch, baseIndex);
}

std::vector<WindowRef> WindowSampler::items (int64_t epoch, int64_t first, int64_t count) const
{
    check (first >= 0 && count >= 0 && first + count <= itemsPerEpoch(), "sampler range out of range");
    const auto perm = order (epoch);
    std::vector<WindowRef> out;
    out.reserve (std::size_t (count));
    for (int64_t i = first; i < first + count; ++i)
    {
        const auto baseIndex = (*perm)[std::size_t (i)];
        out.push_back (resolve (base[std::size_t (baseIndex)], epoch, baseIndex));
    }
    return out;
}

} // namespace ictus
