#include "diffusion/DiffusionTraining.h"

#include "ictus/Error.h"

#include <cmath>

namespace ictus
{

std::pair<std::vector<float>, double> motionStatistics (const ConductorDataset& data)
{
    constexpr std::size_t width = layout::joints * 2;
    std::vector<double> sum (width, 0.0), squares (width, 0.0);
    double count = 0.0;
    for (int i = 0; i < data.size(); ++i)
    {
        const auto m = data.readMotion (i);
        for (std::size_t k = 0; k < m.xy.size(); ++k)
            sum[k % width] += m.xy[k], squares[k % width] += double (m.xy[k]) * m.xy[k];
        count += m.frames;
    }
    check (count > 1, data.folder() + ": no motion to take statistics of");
    std::vector<float> mean (width);
    double variance = 0.0;
    for (std::size_t j = 0; j < width; ++j)
    {
        mean[j] = float (sum[j] / count);
        variance += std::max (0.0, squares[j] / count - (sum[j] / count) * (sum[j] / count)) / double (width);
    }
    check (variance > 0.0, data.folder() + ": the motion does not move");
    return { mean, std::sqrt (variance) };
}

LossTerms trainingStep (DiffusionModel& model, const torch::Tensor& mel, const torch::Tensor& x0,
                        const TrainingStepOptions& options, torch::Generator& gen)
{
    check (mel.dim() == 3 && x0.dim() == 3 && (mel.size (1) + 2) / 3 == x0.size (1),
           "training step: mel " + c10::str (mel.sizes()) + " must be (B, 3T, 128) for motion "
               + c10::str (x0.sizes()));
    return trainingStepFromFeatures (model, model->musicFeatures (mel, options.switches.faithfulEncoderBatchNorm), x0,
                                     options, gen);
}

LossTerms trainingStepFromFeatures (DiffusionModel& model, const torch::Tensor& features, const torch::Tensor& x0,
                                    const TrainingStepOptions& options, torch::Generator& gen)
{
    if (model->config.motionMean.empty())
        return trainingStep (model->denoiser, model->diffusion, x0, features, options, gen);
    auto o = options;
    if (options.motionFeatures)
        o.motionFeatures = [&] (const torch::Tensor& x)
        { return options.motionFeatures (model->denormalizeMotion (x)); };
    const double scale = model->config.motionScale;
    o.limbSpace = [&model, scale] (const torch::Tensor& x) { return model->denormalizeMotion (x) / scale; };
    return trainingStep (model->denoiser, model->diffusion, model->normalizeMotion (x0), features, o, gen);
}

} // namespace ictus
