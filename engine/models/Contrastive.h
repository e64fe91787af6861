#pragma once

#include "models/M2SNet.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <random>
#include <string>

namespace ictus
{

/** The contrastive stage's training recipe (spec §3.4). The defaults are the paper's / reference code's. */
struct ContrastiveRecipe
{
    int batchSize = 10;         ///< DataLoader batch; an incomplete last batch is skipped
    double learningRate = 1e-3; ///< Adam, default betas
    int epochs = 400;
    double sampleSeconds = 30.0; ///< one training sample (2 per 60 s file)
    double clipSeconds = 10.0;   ///< one clip of a pair; must be <= sampleSeconds / 3 for hard pairs
    bool shuffle = false;        ///< the reference does not shuffle
    int evaluateEvery = 5;       ///< epochs (DC; VC used 10)
    uint64_t seed = 19990319;    ///< torch and numpy seed of the reference

    /** The recipe as JSON (stored in checkpoints' metadata). */
    nlohmann::json toJson() const;

    /** A recipe from JSON; missing fields keep the defaults. Throws ictus::Error on invalid values. */
    static ContrastiveRecipe fromJson (const nlohmann::json& json);

    /** Throws ictus::Error when the values are unusable (non-positive sizes, clip too long for the sample). */
    void validate() const;
};

/** How the negative pair is built (spec §3.4 PairBuilder). */
enum class PairMode
{
    easy,     ///< s ~ U[0, S - c); the second pair is the batch reversed (negatives from other songs)
    hard,     ///< s1 ~ U[0, S - 2c), s2 = s1 + c + U[0, S - 2c - s1): same sample, no overlap
    superHard ///< s1 ~ U[0, S - c - 5), s2 = s1 + U[0, 4.5) s: same sample, overlapping (B14: not 0.5-5 s)
};

/** The reference schedule: easy in epoch 0, hard from epoch 1 on. */
PairMode pairModeForEpoch (int epoch);

/** "easy", "hard", "super_hard". */
std::string pairModeName (PairMode mode);

/** Two synchronised (music, motion) clip pairs of a batch; pair i = (mel_i, motion_i). */
struct ContrastivePairs
{
    torch::Tensor mel1, motion1, mel2, motion2; ///< (B, 90c, 128) and (B, 30c, 13, 2)
    double start1 = 0.0, start2 = 0.0;          ///< clip starts in seconds (shared by the batch)
};

/** Cuts the pairs from a batch of samples: mel (B, 90S, 128) and motion (B, 30S, 13, 2). One offset per call,
    shared by the batch. Clips start at motion frame int(30 s) and mel frame 3 x that, so every clip has exactly
    90c mel and 30c motion frames (the reference's separate int() truncation can give 899/901, B12). */
ContrastivePairs buildPairs (const torch::Tensor& mel, const torch::Tensor& motion, PairMode mode, double clipSeconds,
                             std::mt19937_64& rng);

/** The result of one contrastive forward over a set of pairs. */
struct ContrastiveOutcome
{
    torch::Tensor
        loss; ///< BCE(p11,1) + BCE(p12,0) + BCE(p22,1) + BCE(p21,0), p_ij = time-mean of M2SNet(music_i, motion_j)
    double accuracy = 0.0;    ///< (#frames p11 > 0.5 + #frames p12 < 0.5) / (2 B T), the reference's logged accuracy
    double syncMean = 0.0;    ///< mean of p11 (in-sync output)
    double nonSyncMean = 0.0; ///< mean of p12 (out-of-sync output)
};

/** The four-term BCE objective and per-frame accuracy (spec §3.4); differentiable unless grad is off. */
ContrastiveOutcome contrastiveObjective (M2SNet& net, const ContrastivePairs& pairs);

/** The per-frame accuracy from per-frame outputs p11 (in sync) and p12 (out of sync), each (B, T, 1). */
double syncAccuracy (const torch::Tensor& p11, const torch::Tensor& p12);

/** Adam with the recipe's learning rate over the network's parameters, as the reference trains. */
std::unique_ptr<torch::optim::Adam> makeContrastiveOptimizer (M2SNet& net, const ContrastiveRecipe& recipe);

/** One training step: train mode, objective, backward, Adam step. Returns the outcome (loss detached). */
ContrastiveOutcome contrastiveTrainStep (M2SNet& net, torch::optim::Optimizer& optimizer,
                                         const ContrastivePairs& pairs);

/** Evaluation of pairs in eval mode under NoGradGuard (spec §3.4 evaluation). */
ContrastiveOutcome contrastiveEvaluate (M2SNet& net, const ContrastivePairs& pairs);

} // namespace ictus
