// MSE, SE, latent MSE, Diversity (spec §7) in float64.
#include "metrics/Metrics.h"

#include "ictus/Error.h"

#include <random>
#include <string>

namespace ictus
{
namespace
{

/** "(a, b, c)" for error messages. */
std::string shapeText (const torch::Tensor& t)
{
    std::string text = "(";
    for (int64_t d = 0; d < t.dim(); ++d)
        text += (d ? ", " : "") + std::to_string (t.size (d));
    return text + ")";
}

/** Checks two clip lists pair up: same count (> 0), each pair the same shape. */
void checkPaired (const ClipTensors& a, const ClipTensors& b, const std::string& metric)
{
    check (! a.empty(), metric + ": no clips");
    if (a.size() != b.size())
        throw Error (metric, "the two clip lists differ in length", std::to_string (a.size()),
                     std::to_string (b.size()));
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].sizes() != b[i].sizes())
            throw Error (metric, "clip " + std::to_string (i) + " differs in shape", shapeText (a[i]),
                         shapeText (b[i]));
}

/** The mean over clips of a per-clip reduction of (a - b) in float64. */
template<typename Reduce>
double meanOverClips (const ClipTensors& a, const ClipTensors& b, const std::string& metric, Reduce reduce)
{
    checkPaired (a, b, metric);
    torch::NoGradGuard noGrad;
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i)
        sum += reduce (a[i].to (torch::kFloat64) - b[i].to (torch::kFloat64)).template item<double>();
    return sum / double (a.size());
}

} // namespace

double motionMse (const ClipTensors& predicted, const ClipTensors& truth)
{
    return meanOverClips (predicted, truth, "MSE", [] (const torch::Tensor& d) { return d.square().mean(); });
}

double motionJitter (const ClipTensors& motions)
{
    check (! motions.empty(), "jitter: no clips");
    torch::NoGradGuard noGrad;
    double sum = 0.0;
    for (const auto& clip : motions)
        if (clip.size (0) >= 3)
        {
            const auto x = clip.to (torch::kFloat64);
            sum += (x.slice (0, 2) - 2.0 * x.slice (0, 1, -1) + x.slice (0, 0, -2)).abs().mean().item<double>();
        }
    return sum / double (motions.size());
}

double featureL1 (const ClipTensors& predictedFeatures, const ClipTensors& truthFeatures)
{
    return meanOverClips (predictedFeatures, truthFeatures, "SE",
                          [] (const torch::Tensor& d) { return d.abs().mean(); });
}

double featureMse (const ClipTensors& predictedFeatures, const ClipTensors& truthFeatures)
{
    return meanOverClips (predictedFeatures, truthFeatures, "latent MSE",
                          [] (const torch::Tensor& d) { return d.square().mean(); });
}

double clipRowL1 (const torch::Tensor& a, const torch::Tensor& b)
{
    check (a.sizes() == b.sizes(), "diversity: clips differ in shape: " + shapeText (a) + " vs " + shapeText (b));
    check (a.dim() >= 1 && a.numel() > 0, "diversity: a clip's features are empty");
    torch::NoGradGuard noGrad;
    const auto d = (a.to (torch::kFloat64) - b.to (torch::kFloat64)).abs();
    const auto rows = a.dim() == 1 ? d.reshape ({ 1, -1 }) : d.reshape ({ -1, a.size (a.dim() - 1) });
    return rows.sum (1).mean().item<double>();
}

std::vector<int64_t> randomPermutation (int64_t n, uint64_t seed)
{
    check (n >= 0, "randomPermutation: n must not be negative");
    std::vector<int64_t> order (static_cast<std::size_t> (n));
    for (int64_t i = 0; i < n; ++i)
        order[std::size_t (i)] = i;
    std::mt19937_64 rng (seed);
    for (int64_t i = n - 1; i > 0; --i)
    {
        std::uniform_int_distribution<int64_t> pick (0, i);
        std::swap (order[std::size_t (i)], order[std::size_t (pick (rng))]);
    }
    return order;
}

double diversityPaper (const ClipTensors& features, const std::vector<int64_t>& permutation, int64_t maxClips)
{
    check (! features.empty(), "diversity: no clips");
    const int64_t n = int64_t (features.size()), count = std::min (n, maxClips);
    if (int64_t (permutation.size()) < count)
        throw Error ("diversity", "the permutation is too short", std::to_string (count),
                     std::to_string (permutation.size()));
    double sum = 0.0;
    for (int64_t i = 0; i < count; ++i)
    {
        const int64_t j = permutation[std::size_t (i)];
        check (j >= 0 && j < n, "diversity: permutation entry " + std::to_string (j) + " is out of range");
        sum += clipRowL1 (features[std::size_t (i)], features[std::size_t (j)]);
    }
    return sum / double (count); // equal row counts: the mean over clips is the mean over the vstacked rows
}

double diversityPaper (const ClipTensors& features, uint64_t seed, int64_t maxClips)
{
    return diversityPaper (features, randomPermutation (int64_t (features.size()), seed), maxClips);
}

std::vector<std::pair<int64_t, int64_t>> randomDistinctPairs (int64_t n, int64_t count, uint64_t seed)
{
    check (n >= 2, "diversity: random distinct pairs need at least 2 clips, got " + std::to_string (n));
    std::mt19937_64 rng (seed);
    std::uniform_int_distribution<int64_t> first (0, n - 1), other (0, n - 2);
    std::vector<std::pair<int64_t, int64_t>> pairs;
    for (int64_t k = 0; k < count; ++k)
    {
        const int64_t i = first (rng);
        int64_t j = other (rng);
        j += j >= i ? 1 : 0; // uniform over the n - 1 clips other than i
        pairs.emplace_back (i, j);
    }
    return pairs;
}

double diversityOfPairs (const ClipTensors& features, const std::vector<std::pair<int64_t, int64_t>>& pairs)
{
    check (! pairs.empty(), "diversity: no pairs");
    const int64_t n = int64_t (features.size());
    double sum = 0.0;
    for (const auto& [i, j] : pairs)
    {
        check (i >= 0 && i < n && j >= 0 && j < n, "diversity: a pair index is out of range");
        check (i != j,
               "diversity: the corrected protocol never pairs a clip with itself (pair " + std::to_string (i) + ")");
        sum += clipRowL1 (features[std::size_t (i)], features[std::size_t (j)]);
    }
    return sum / double (pairs.size());
}

double diversityCorrected (const ClipTensors& features, uint64_t seed, int64_t pairs)
{
    const int64_t n = int64_t (features.size());
    return diversityOfPairs (features, randomDistinctPairs (n, pairs > 0 ? pairs : n, seed));
}

} // namespace ictus
