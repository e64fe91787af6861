#include "diffusion/FeatureCache.h"

#include "ictus/Error.h"
#include "core/NpyTensor.h"
#include "beats/BeatPhase.h"

namespace ictus
{

namespace
{
/** A clip's condition (frames, 64, 67 or 73): for a beat-phase model asked for the truth, the phase of the clip's
    true beats (and bars) where it has them (and then no tracking at all), else the model's own. */
torch::Tensor conditionOf (DiffusionModel& model, const torch::Tensor& mel, const std::string& folder,
                           BeatSource source)
{
    const auto grid =
        model->config.beatPhase && source == BeatSource::truthWhereKnown ? readTruthGrid (folder) : BeatGrid {};
    if (grid.seconds.size() < 2)
        return model->musicFeatures (mel.unsqueeze (0), false)[0].contiguous();
    auto encoded = model->encoderFeatures (mel.unsqueeze (0), false)[0];
    return torch::cat ({ encoded, model->beatRows (grid, int (encoded.size (0))).to (encoded.dtype()) }, 1)
        .contiguous();
}
} // namespace

MusicFeatureCache::MusicFeatureCache (DiffusionModel& model, const ConductorDataset& data, BeatSource beats,
                                      const std::function<void (int, int)>& progress)
{
    clips.reserve (std::size_t (data.size()));
    for (int i = 0; i < data.size(); ++i)
    {
        const auto mel = readNpyTensor (data.clip (i).melPath).to (torch::kFloat32);
        check (mel.dim() == 2 && mel.size (1) == layout::melBins,
               data.clip (i).melPath + ": mel must be (frames, 128)");
        clips.push_back (conditionOf (model, mel, data.clip (i).folder, beats));
        if (progress)
            progress (i + 1, data.size());
    }
}

torch::Tensor MusicFeatureCache::batch (const std::vector<WindowRef>& windows, int frames) const
{
    std::vector<torch::Tensor> rows;
    rows.reserve (windows.size());
    for (const auto& w : windows)
    {
        check (w.clip >= 0 && w.clip < int (clips.size()), "feature cache: no clip " + std::to_string (w.clip));
        const auto& f = clips[std::size_t (w.clip)];
        check (w.start >= 0 && w.start + frames <= f.size (0),
               "feature cache: window [" + std::to_string (w.start) + ", " + std::to_string (w.start + frames)
                   + ") leaves clip " + std::to_string (w.clip) + " of " + std::to_string (f.size (0)) + " frames");
        rows.push_back (f.narrow (0, w.start, frames));
    }
    return torch::stack (rows);
}

std::size_t MusicFeatureCache::bytes() const
{
    std::size_t total = 0;
    for (const auto& c : clips)
        total += std::size_t (c.numel()) * c.element_size();
    return total;
}

} // namespace ictus
