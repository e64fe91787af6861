#include "report/OtherClips.h"

#include "ictus/Error.h"
#include "metrics/Metrics.h"
#include "support/Progress.h"

#include <algorithm>
#include <filesystem>
#include <numeric>

namespace ictus::cli
{

OtherClips::OtherClips (const std::string& root, const std::string& evaluatedSplit)
{
    for (const std::string other : { "train", "val", "test" })
        if (other != evaluatedSplit && std::filesystem::is_directory (std::filesystem::path (root) / other))
            try
            {
                splits.emplace_back (root, other, BadFolderPolicy::skip);
                for (int i = 0; i < splits.back().size(); ++i)
                    pool.emplace_back (splits.size() - 1, i);
            }
            catch (const Error&)
            {
            } // an empty or unreadable split adds nothing
}

Motion OtherClips::motion (int index) const
{
    const auto& [split, clip] = pool.at (std::size_t (index));
    return splits[split].readMotion (clip);
}

std::vector<int> OtherClips::draw (int n, std::mt19937_64& rng) const
{
    check (n <= size(), "other clips: " + std::to_string (n) + " asked for, " + std::to_string (size()) + " held");
    std::vector<int> order (pool.size());
    std::iota (order.begin(), order.end(), 0);
    std::shuffle (order.begin(), order.end(), rng);
    order.resize (std::size_t (n));
    return order;
}

namespace
{
double percentile (const std::vector<double>& sorted, double q)
{
    return sorted[std::min (sorted.size() - 1, std::size_t (q * double (sorted.size() - 1) + 0.5))];
}
} // namespace

nlohmann::json fgdFloor (const OtherClips& others, const std::vector<torch::Tensor>& truthFeatures,
                         const ClipFeature& feature, int draws, uint64_t seed)
{
    const int n = int (truthFeatures.size());
    if (draws <= 0 || others.size() < n || n < 2)
        return nullptr;
    std::vector<torch::Tensor> pool;
    Progress progress ("FGD floor: features of other clips", double (others.size()), { "clips" });
    for (int i = 0; i < others.size(); progress.update (++i))
        pool.push_back (feature (others.motion (i)));
    progress.finish();
    std::mt19937_64 rng (seed);
    std::vector<double> fgd;
    for (int d = 0; d < draws; ++d)
    {
        std::vector<torch::Tensor> pick;
        for (int i : others.draw (n, rng))
            pick.push_back (pool[std::size_t (i)]);
        fgd.push_back (fgdCorrected (truthFeatures, pick).distance);
    }
    std::sort (fgd.begin(), fgd.end());
    return { { "draws", draws },
             { "clips", n },
             { "pool", others.size() },
             { "mean", std::accumulate (fgd.begin(), fgd.end(), 0.0) / draws },
             { "median", percentile (fgd, 0.5) },
             { "p05", percentile (fgd, 0.05) },
             { "p95", percentile (fgd, 0.95) },
             { "min", fgd.front() } };
}

} // namespace ictus::cli
