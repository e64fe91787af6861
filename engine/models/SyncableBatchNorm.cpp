#include "models/SyncableBatchNorm.h"
#include "ictus/Error.h"

#include <torch/nn/functional/batchnorm.h>

#include <algorithm>

namespace ictus
{

namespace
{
constexpr double defaultEps = 1e-5, defaultMomentum = 0.1; // torch::nn::BatchNormOptions' defaults

BatchNormStatistics& installed()
{
    static BatchNormStatistics statistics;
    return statistics;
}
} // namespace

void setBatchNormStatistics (BatchNormStatistics statistics)
{
    installed() = std::move (statistics);
}

SyncableBatchNormImpl::SyncableBatchNormImpl (int64_t features, std::vector<int64_t> ranks)
    : channels (features), inputRanks (std::move (ranks))
{
    reset();
}

void SyncableBatchNormImpl::reset()
{
    weight = register_parameter ("weight", torch::ones ({ channels }));
    bias = register_parameter ("bias", torch::zeros ({ channels }));
    running_mean = register_buffer ("running_mean", torch::zeros ({ channels }));
    running_var = register_buffer ("running_var", torch::ones ({ channels }));
    num_batches_tracked = register_buffer ("num_batches_tracked", torch::tensor (0, torch::kLong));
}

torch::Tensor SyncableBatchNormImpl::forward (const torch::Tensor& input)
{
    check (std::find (inputRanks.begin(), inputRanks.end(), input.dim()) != inputRanks.end()
               && input.size (1) == channels,
           "BatchNorm of " + std::to_string (channels) + " channels: unexpected input " + c10::str (input.sizes()));
    if (is_training())
        num_batches_tracked += 1;
    if (is_training() && installed())
        return installed() (input, { defaultEps, defaultMomentum, weight, bias, running_mean, running_var });
    return torch::nn::functional::detail::batch_norm (input, running_mean, running_var, weight, bias, is_training(),
                                                      defaultMomentum, defaultEps);
}

void SyncableBatchNormImpl::pretty_print (std::ostream& stream) const
{
    stream << "ictus::SyncableBatchNorm(" << channels << ", eps=" << defaultEps << ", momentum=" << defaultMomentum
           << ")";
}

} // namespace ictus
