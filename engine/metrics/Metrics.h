#pragma once

// Evaluation metrics of spec §7 under two protocols: `paper` (the reference code, quirks B6/B7 included) and
// `corrected`. Every function takes already-computed tensors (motions, or motion-encoder features per clip); none
// runs a model. All arithmetic is float64 whatever the input dtype.

#include <torch/torch.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace ictus
{

/** Per-clip tensors of one shape (e.g. motions (T, 13, 2), or features (64, T) channel-first). */
using ClipTensors = std::vector<torch::Tensor>;

// ---- Reconstruction -------------------------------------------------------------------------------------------

/** MSE (spec §7): per clip the mean over all elements of (pred - truth)^2, then the mean over clips. */
double motionMse (const ClipTensors& predicted, const ClipTensors& truth);

/** SE as VC computes it: per clip the mean |E(pred) - E(truth)| over the features, then the mean over clips. */
double featureL1 (const ClipTensors& predictedFeatures, const ClipTensors& truthFeatures);

/** "Latent MSE" of DC eval_old_metrics: per clip the mean (E(pred) - E(truth))^2, then the mean over clips. */
double featureMse (const ClipTensors& predictedFeatures, const ClipTensors& truthFeatures);

/** Jitter: per clip (T, ...) the mean |x[t+1] - 2 x[t] + x[t-1]| over frames and coordinates, then the mean over
    clips (clips shorter than 3 frames count 0). Pose noise shows here long before it shows in the other metrics. */
double motionJitter (const ClipTensors& motions);

// ---- Frechet distance -----------------------------------------------------------------------------------------

/** A Gaussian fitted to rows: mean (D) and covariance (D, D), float64, np.cov(rowvar=False) with ddof 1. */
struct Gaussian
{
    torch::Tensor mean;
    torch::Tensor covariance;
};

/** Fits a Gaussian to the rows of a (N, D) matrix (N >= 2). */
Gaussian fitGaussian (const torch::Tensor& rows);

/** A Frechet distance and how it was reached. */
struct FrechetResult
{
    double distance = 0.0;     ///< |mu1 - mu2|^2 + tr S1 + tr S2 - 2 tr sqrt(S1 S2); 1e10 on the fallback
    bool retried = false;      ///< the first attempt was not finite and eps * I was added to both covariances
    bool fellBack = false;     ///< the imaginary part exceeded 1e-3, so distance = 1e10 (reference behaviour)
    double maxImaginary = 0.0; ///< the largest sqrt(-lambda) over negative eigenvalues of sqrt(S1) S2 sqrt(S1)
};

/** The Frechet distance of two Gaussians, tr sqrtm(S1 S2) as sum sqrt(eig(sqrt(S1) S2 sqrt(S1))) with symmetric
    eigendecompositions (spec §11). Keeps the reference's eps retry on non-finite results and its 1e10 fallback
    when an eigenvalue's imaginary square root exceeds 1e-3. */
FrechetResult frechetDistance (const Gaussian& first, const Gaussian& second, double eps = 1e-6);

/** np.vstack of per-clip (R, D) tensors into one (sum R, D) float64 matrix (all clips the same D). */
torch::Tensor stackRows (const ClipTensors& clips);

/** FGD, paper protocol (spec §7, bug B6): each clip's (64, T) channel rows vstacked, a Gaussian in R^T. */
FrechetResult fgdPaper (const ClipTensors& realFeatures, const ClipTensors& generatedFeatures);

/** How the corrected FGD turns a clip's (C, T) features into samples of a Gaussian in R^C. */
enum class ClipPooling
{
    timeMean, ///< one C-dim sample per clip: the features averaged over time (the default)
    frames    ///< T samples per clip: every frame's C-dim feature vector
};

/** Per-clip (C, T) channel-first features to (N, C) (timeMean) or (N * T, C) (frames) samples. */
torch::Tensor clipSamples (const ClipTensors& features, ClipPooling pooling);

/** FGD, corrected protocol: the standard FID formula in float64 over per-clip feature vectors in R^C. */
FrechetResult fgdCorrected (const ClipTensors& realFeatures, const ClipTensors& generatedFeatures,
                            ClipPooling pooling = ClipPooling::timeMean);

/** feat_dist of eval_new_metrics (printed there): rows i of both stacks paired, mean over rows of sum |r - g|. */
double featureDistancePaper (const ClipTensors& realFeatures, const ClipTensors& generatedFeatures);

// ---- Diversity ------------------------------------------------------------------------------------------------

/** The distance of two clips' (R, D) features as the paper's Diversity takes it: mean over rows of sum |a - b|. */
double clipRowL1 (const torch::Tensor& a, const torch::Tensor& b);

/** A seeded uniform random permutation of 0..n-1 (Fisher-Yates on std::mt19937_64). */
std::vector<int64_t> randomPermutation (int64_t n, uint64_t seed);

/** Diversity, paper protocol with a given permutation: clip i of the first maxClips against clip permutation[i]
    (fixed points pair a clip with itself and add 0). Needs at least min(n, maxClips) permutation entries. */
double diversityPaper (const ClipTensors& features, const std::vector<int64_t>& permutation, int64_t maxClips = 500);

/** Diversity, paper protocol with a seeded randperm(n)[:maxClips]. */
double diversityPaper (const ClipTensors& features, uint64_t seed, int64_t maxClips = 500);

/** count seeded random pairs (i, j) of 0..n-1 with i != j, each drawn uniformly (n >= 2). */
std::vector<std::pair<int64_t, int64_t>> randomDistinctPairs (int64_t n, int64_t count, uint64_t seed);

/** Diversity, corrected protocol: the mean clipRowL1 over the given pairs (a pair with i == j is an error). */
double diversityOfPairs (const ClipTensors& features, const std::vector<std::pair<int64_t, int64_t>>& pairs);

/** Diversity, corrected protocol: pairs = 0 means n pairs; random distinct pairs, seeded. */
double diversityCorrected (const ClipTensors& features, uint64_t seed, int64_t pairs = 0);

} // namespace ictus
