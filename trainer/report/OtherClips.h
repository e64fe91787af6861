#pragma once

// Other pieces' ground-truth motion for `ictus evaluate`: the random-other-clip baseline and the FGD that motion of
// the data's own distribution gets at the evaluated number of clips (its noise floor).

#include "ictus/Types.h"
#include "data/Dataset.h"

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace ictus::cli
{

/** The clips of a dataset's splits other than the evaluated one (train, val, test in that order). */
class OtherClips
{
public:
    /** Opens every other split of `root` that exists and holds valid clips (others are skipped). */
    OtherClips (const std::string& root, const std::string& evaluatedSplit);

    /** The number of clips. */
    int size() const { return int (pool.size()); }

    /** One clip's motion. */
    Motion motion (int index) const;

    /** n distinct clip indices in random order (n <= size()). */
    std::vector<int> draw (int n, std::mt19937_64& rng) const;

private:
    std::vector<ConductorDataset> splits;
    std::vector<std::pair<std::size_t, int>> pool; ///< (split, clip)
};

/** A clip's per-clip FGD feature (C, 1) from its motion. */
using ClipFeature = std::function<torch::Tensor (const Motion&)>;

/** The corrected FGD against `truthFeatures` of `draws` random draws of as many clips from `others`: mean, median,
    5th and 95th percentiles and minimum (JSON), or null when `others` holds fewer clips than the truth. */
nlohmann::json fgdFloor (const OtherClips& others, const std::vector<torch::Tensor>& truthFeatures,
                         const ClipFeature& feature, int draws, uint64_t seed);

} // namespace ictus::cli
