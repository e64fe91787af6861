#include "distributed/SyncBatchNorm.h"
#include "models/SyncableBatchNorm.h"

#include <torch/torch.h>

namespace ictus::cli
{

namespace
{
/** y = the sum over ranks of x; its backward sums the ranks' gradients the same way (the adjoint of a sum to all). */
struct AllReduceSum : public torch::autograd::Function<AllReduceSum>
{
    static torch::Tensor forward (torch::autograd::AutogradContext* ctx, const torch::Tensor& x, int64_t worldAddress)
    {
        ctx->saved_data["world"] = worldAddress;
        std::vector<torch::Tensor> sums { x.detach().clone().contiguous() };
        reinterpret_cast<World*> (worldAddress)->sum (sums, "the BatchNorm statistics");
        return sums[0];
    }

    static torch::autograd::variable_list backward (torch::autograd::AutogradContext* ctx,
                                                    torch::autograd::variable_list grads)
    {
        std::vector<torch::Tensor> sums { grads[0].contiguous().clone() };
        reinterpret_cast<World*> (ctx->saved_data["world"].toInt())->sum (sums, "the BatchNorm gradients");
        return { sums[0], torch::Tensor() };
    }
};

torch::Tensor normaliseOverTheJob (World& world, const torch::Tensor& x, const BatchNormLayer& layer)
{
    std::vector<int64_t> dims { 0 };
    for (int64_t d = 2; d < x.dim(); ++d)
        dims.push_back (d);
    const auto channels = x.size (1);
    const auto count = double (x.numel() / channels);
    // sums in double: the variance as E[x^2] - E[x]^2 would lose digits to cancellation in float
    const auto local = torch::cat ({ x.sum (dims, false, torch::kFloat64), (x * x).sum (dims, false, torch::kFloat64),
                                     torch::full ({ 1 }, count, x.options().dtype (torch::kFloat64)) });
    const auto total = AllReduceSum::apply (local, reinterpret_cast<int64_t> (&world));
    const auto n = total[2 * channels].item<double>();
    const auto mean64 = total.narrow (0, 0, channels) / n;
    const auto variance =
        (total.narrow (0, channels, channels) / n - mean64 * mean64).clamp_min (0.0).to (x.scalar_type());
    const auto mean = mean64.to (x.scalar_type());
    {
        torch::NoGradGuard noGrad; // as torch's batch_norm: the running variance is the unbiased one
        layer.runningMean.mul_ (1.0 - layer.momentum).add_ (mean.detach() * layer.momentum);
        layer.runningVar.mul_ (1.0 - layer.momentum)
            .add_ (variance.detach() * (layer.momentum * n / std::max (1.0, n - 1.0)));
    }
    std::vector<int64_t> shape (std::size_t (x.dim()), 1);
    shape[1] = channels;
    return (x - mean.view (shape)) * torch::rsqrt (variance.view (shape) + layer.eps) * layer.weight.view (shape)
           + layer.bias.view (shape);
}
} // namespace

SyncBatchNormScope::SyncBatchNormScope (World& world)
{
    if (! world.options().distributed())
        return;
    setBatchNormStatistics ([&world] (const torch::Tensor& x, const BatchNormLayer& layer)
                            { return normaliseOverTheJob (world, x, layer); });
    installed = true;
}

SyncBatchNormScope::~SyncBatchNormScope()
{
    if (installed)
        setBatchNormStatistics ({});
}

} // namespace ictus::cli
