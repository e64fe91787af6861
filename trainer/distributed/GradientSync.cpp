#include "distributed/GradientSync.h"

#include <chrono>

namespace ictus::cli
{

GradientSync::GradientSync (World& worldIn, std::vector<torch::Tensor> parameters, int64_t bucketBytes)
    : world (worldIn), params (std::move (parameters))
{
    if (! world.options().distributed() || params.empty())
        return;
    int64_t elements = 0;
    Bucket current;
    const auto close = [&]
    {
        current.flat =
            torch::zeros ({ elements }, params.front().options().dtype (torch::kFloat32)); // on the model's device
        buckets.push_back (std::move (current));
        current = {};
        elements = 0;
    };
    for (int i = int (params.size()) - 1; i >= 0; --i)
    {
        current.members.push_back (i);
        elements += params[std::size_t (i)].numel();
        if (elements * int64_t (sizeof (float)) >= bucketBytes)
            close();
    }
    elements += int64_t (params.size()) + 1; // per parameter: the ranks that had a gradient; then the stop flag
    close();
}

int64_t GradientSync::parameterCount() const
{
    int64_t n = 0;
    for (const auto& p : params)
        n += p.numel();
    return n;
}

void GradientSync::writeFlags (torch::Tensor flags, bool stopRequested) const
{
    auto host = torch::zeros ({ flags.size (0) }, torch::kFloat32);
    float* f = host.data_ptr<float>();
    for (std::size_t i = 0; i < params.size(); ++i)
        f[i] = params[i].grad().defined() ? 1.0f : 0.0f;
    f[params.size()] = stopRequested ? 1.0f : 0.0f;
    flags.copy_ (host);
}

bool GradientSync::average (bool stopRequested)
{
    if (buckets.empty())
        return stopRequested;
    const auto start = std::chrono::steady_clock::now();
    torch::NoGradGuard noGrad;
    std::vector<torch::Tensor> flats;
    for (auto& bucket : buckets)
    {
        int64_t offset = 0;
        for (int i : bucket.members)
        {
            const auto& p = params[std::size_t (i)];
            auto slice = bucket.flat.narrow (0, offset, p.numel());
            if (p.grad().defined())
                slice.copy_ (p.grad().reshape (-1));
            else
                slice.zero_();
            offset += p.numel();
        }
        if (&bucket == &buckets.back())
            writeFlags (bucket.flat.narrow (0, offset, bucket.flat.size (0) - offset), stopRequested);
        flats.push_back (bucket.flat);
    }
    world.sum (flats, "the gradients");
    const auto& last = buckets.back().flat;
    const auto flags = last.narrow (0, last.size (0) - int64_t (params.size()) - 1, int64_t (params.size()) + 1).cpu();
    const float* had = flags.data_ptr<float>();
    const float scale = 1.0f / float (world.size());
    for (auto& bucket : buckets)
    {
        int64_t offset = 0;
        for (int i : bucket.members)
        {
            auto& p = params[std::size_t (i)];
            auto mean = bucket.flat.narrow (0, offset, p.numel()).view (p.sizes()) * scale;
            offset += p.numel();
            if (had[i] == 0.0f)
                continue; // no rank had one: stays undefined, as in one process (Adam skips it)
            if (p.grad().defined())
                p.mutable_grad().copy_ (mean);
            else
                p.mutable_grad() = mean;
        }
    }
    const bool stop = had[params.size()] > 0.0f;
    seconds = std::chrono::duration<double> (std::chrono::steady_clock::now() - start).count();
    return stop;
}

} // namespace ictus::cli
