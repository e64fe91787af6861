#pragma once

// The random draws of a training step, row by row. Drawn from one generator, a batch's rows depend on the whole
// batch; drawn from each sample's own key (its data loader's (seed, epoch, item)), a sample's noise, time step and
// masks are the same whichever batch or process it is in: what data parallelism needs to match one process.

#include <torch/types.h>

#include <cstdint>
#include <vector>

namespace ictus
{

/** Random tensors with one row per sample of a batch. */
class SampleDraws
{
public:
    /** Every row from one generator, in one draw per call (as a plain torch::rand over the batch). */
    SampleDraws (torch::Generator& generator, int64_t rows);

    /** Row i from a generator seeded with keys[i]. */
    explicit SampleDraws (const std::vector<uint64_t>& keys);

    /** The number of rows. */
    int64_t rows() const { return count; }

    /** Integers uniform in [low, high), shape (rows, perRow...), int64. */
    torch::Tensor randint (int64_t low, int64_t high, const std::vector<int64_t>& perRow = {});

    /** Uniform in [0, 1), shape (rows, perRow...), float32. */
    torch::Tensor rand (const std::vector<int64_t>& perRow);

    /** Standard normal, shape (rows, perRow...), float32. */
    torch::Tensor randn (const std::vector<int64_t>& perRow);

private:
    template<typename Draw>
    torch::Tensor draw (const std::vector<int64_t>& perRow, Draw&& one);

    torch::Generator* shared = nullptr;
    std::vector<torch::Generator> own;
    int64_t count = 0;
};

} // namespace ictus
