#include "diffusion/SampleDraws.h"
#include "ictus/Error.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

namespace ictus
{

SampleDraws::SampleDraws (torch::Generator& generator, int64_t rows) : shared (&generator), count (rows) {}

SampleDraws::SampleDraws (const std::vector<uint64_t>& keys) : count (int64_t (keys.size()))
{
    own.reserve (keys.size());
    for (auto key : keys)
        own.push_back (at::detail::createCPUGenerator (key));
}

template<typename Draw>
torch::Tensor SampleDraws::draw (const std::vector<int64_t>& perRow, Draw&& one)
{
    if (shared != nullptr)
    {
        std::vector<int64_t> shape { count };
        shape.insert (shape.end(), perRow.begin(), perRow.end());
        return one (shape, *shared);
    }
    check (count > 0, "sample draws: a batch without rows");
    std::vector<torch::Tensor> rowsDrawn;
    rowsDrawn.reserve (own.size());
    for (auto& generator : own)
        rowsDrawn.push_back (one (perRow, generator));
    return torch::stack (rowsDrawn);
}

torch::Tensor SampleDraws::randint (int64_t low, int64_t high, const std::vector<int64_t>& perRow)
{
    return draw (perRow, [&] (const std::vector<int64_t>& shape, torch::Generator& g)
                 { return torch::randint (low, high, shape, g, torch::kInt64); });
}

torch::Tensor SampleDraws::rand (const std::vector<int64_t>& perRow)
{
    return draw (perRow,
                 [] (const std::vector<int64_t>& shape, torch::Generator& g) { return torch::rand (shape, g); });
}

torch::Tensor SampleDraws::randn (const std::vector<int64_t>& perRow)
{
    return draw (perRow,
                 [] (const std::vector<int64_t>& shape, torch::Generator& g) { return torch::randn (shape, g); });
}

} // namespace ictus
