#pragma once

// The frozen music encoder's features of a whole split, computed once before training, so that a training step
// slices them instead of running the encoder on every window of every batch.

#include "data/Dataset.h"
#include "data/WindowSampler.h"
#include "diffusion/DiffusionModel.h"

#include <functional>
#include <vector>

namespace ictus
{

/** Where a beat-phase model's cached condition takes its beats from. */
enum class BeatSource
{
    tracked,        ///< the music's tracked beats, as generation uses them
    truthWhereKnown ///< a clip's truth.json beats (synthetic data) where it has them, else tracked
};

/** The condition (frames, 64 or 67) of every clip of a split, from the whole clip's mel in one eval-mode pass. */
class MusicFeatureCache
{
public:
    /** An empty cache (training then runs the encoder per window). */
    MusicFeatureCache() = default;

    /** Encodes every clip of data with the model's music encoder (eval-mode BatchNorm), plus the beat phase for a
        beat-phase model from `beats`; progress(done, total) if given. */
    MusicFeatureCache (DiffusionModel& model, const ConductorDataset& data, BeatSource beats = BeatSource::tracked,
                       const std::function<void (int, int)>& progress = {});

    /** True when nothing is cached. */
    bool empty() const { return clips.empty(); }

    /** The condition (B, frames, 64 or 67) of windows of the given length; throws when a window leaves its clip. */
    torch::Tensor batch (const std::vector<WindowRef>& windows, int frames) const;

    /** The memory held, in bytes. */
    std::size_t bytes() const;

private:
    std::vector<torch::Tensor> clips;
};

} // namespace ictus
