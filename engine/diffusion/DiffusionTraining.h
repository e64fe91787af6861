#pragma once

// Training the diffusion-stage model: one step from a batch, and the motion statistics that normalize it. Not part
// of inference (ictus_diffusion_training; the trainer and tests link it, generation does not).

#include "data/Dataset.h"
#include "diffusion/DiffusionModel.h"
#include "diffusion/Losses.h"

#include <utility>
#include <vector>

namespace ictus
{

/**
    One training step from a batch of mel (B, 3T, 128) and motion (B, T, 26): music features through the frozen
    encoder (BatchNorm in train mode only under the faithful B10 switch), then Losses' trainingStep. The CLI's
    training loop calls this, then total.backward(), gradient clipping and the optimizer step.
*/
LossTerms trainingStep (DiffusionModel& model, const torch::Tensor& mel, const torch::Tensor& x0,
                        const TrainingStepOptions& options, torch::Generator& gen);

/** The same from the condition (B, T, 64 or 67) already computed (the trainer's feature cache); x0 (B, T, 26) in data
    coordinates, normalized here (the feature loss sees de-normalized motion). */
LossTerms trainingStepFromFeatures (DiffusionModel& model, const torch::Tensor& features, const torch::Tensor& x0,
                                    const TrainingStepOptions& options, torch::Generator& gen);

/** The per-coordinate mean (26) over every frame of a split, and one overall scale: the root mean square of the
    deviations from that mean (one scale keeps the x : y proportions and the losses' relative weights). */
std::pair<std::vector<float>, double> motionStatistics (const ConductorDataset& data);

} // namespace ictus
