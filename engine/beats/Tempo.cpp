// librosa 0.10 tempo(): the autocorrelation tempogram and the log-normal tempo prior (spec §11).
#include "beats/Beats.h"

#include "ictus/Error.h"

#include <torch/torch.h>

#include <cmath>
#include <limits>

namespace ictus
{
namespace
{

/** librosa time_to_frames(acSize): the autocorrelation window length in envelope frames. */
int tempogramWindow (const BeatTrackerOptions& options)
{
    const int frames = int (std::floor (options.acSize * options.frameRate + 1e-9));
    check (frames >= 1, "tempo: the autocorrelation window (ac_size x frame rate) must be at least one frame");
    return frames;
}

/** np.pad(env, win // 2, mode='linear_ramp', end_values=0): ramps from 0 up to each edge value. */
std::vector<double> padLinearRamp (const std::vector<double>& envelope, int half)
{
    const std::size_t n = envelope.size();
    std::vector<double> padded (n + 2 * std::size_t (half), 0.0);
    for (int i = 0; i < half; ++i)
    {
        padded[std::size_t (i)] = envelope.front() * i / half;
        padded[n + std::size_t (half + i)] = envelope.back() * (half - 1 - i) / half;
    }
    std::copy (envelope.begin(), envelope.end(), padded.begin() + half);
    return padded;
}

/** Autocorrelation (lags 0..win-1) of each Hann-windowed frame, each divided by its max |value| (norm=inf). */
torch::Tensor normalizedAutocorrelation (const torch::Tensor& frames, int win)
{
    const auto window = torch::hann_window (win, torch::TensorOptions().dtype (torch::kFloat64)); // periodic
    const int64_t fftSize = 2 * int64_t (win); // >= 2 win - 1: no circular wrap; 1440 = 2^5 3^2 5 for 8 s at 90 Hz
    const auto spectrum = torch::fft::rfft (frames * window, fftSize, 1);
    const auto power = torch::view_as_real (spectrum).square().sum (-1); // |X|^2, as librosa autocorrelate
    const auto ac = torch::fft::irfft (power, fftSize, 1).narrow (1, 0, win);
    auto peak = std::get<0> (ac.abs().max (1, true));
    peak = torch::where (peak < std::numeric_limits<double>::min(), torch::ones_like (peak), peak);
    return ac / peak;
}

} // namespace

/** The time-mean of librosa's autocorrelation tempogram (centred, linear-ramp padded), lags 0..win-1. */
std::vector<double> meanTempogram (const std::vector<double>& envelope, int win)
{
    check (! envelope.empty(), "tempo: the onset envelope is empty");
    torch::NoGradGuard noGrad;
    const auto n = int64_t (envelope.size());
    auto padded = padLinearRamp (envelope, win / 2);
    const auto all = torch::from_blob (padded.data(), { int64_t (padded.size()) }, torch::kFloat64);
    auto sum = torch::zeros ({ win }, torch::kFloat64);
    constexpr int64_t block = 1024; // bounds the memory of the batched FFT
    for (int64_t start = 0; start < n; start += block)
    {
        const auto count = std::min (block, n - start);
        const auto frames = all.narrow (0, start, count + win - 1).unfold (0, win, 1);
        sum += normalizedAutocorrelation (frames, win).sum (0);
    }
    sum /= double (n);
    return std::vector<double> (sum.data_ptr<double>(), sum.data_ptr<double>() + win);
}

double estimateTempo (const std::vector<double>& envelope, const BeatTrackerOptions& options)
{
    check (options.startBpm > 0.0, "tempo: start_bpm must be positive");
    const int win = tempogramWindow (options);
    const auto tg = meanTempogram (envelope, win);
    const auto bpmOf = [&] (int lag)
    { return lag == 0 ? std::numeric_limits<double>::infinity() : 60.0 * options.frameRate / lag; };
    int maxIndex = 0; // np.argmax(bpms < max_tempo): 0 when no lag qualifies
    while (maxIndex < win && ! (bpmOf (maxIndex) < options.maxTempo))
        ++maxIndex;
    if (maxIndex == win)
        maxIndex = 0;
    int best = 0;
    double bestScore = -std::numeric_limits<double>::infinity();
    for (int lag = 1; lag < win; ++lag)
    {
        const double z = (std::log2 (bpmOf (lag)) - std::log2 (options.startBpm)) / options.stdBpm;
        const double prior = lag < maxIndex ? -std::numeric_limits<double>::infinity() : -0.5 * z * z;
        const double score = std::log1p (1e6 * tg[std::size_t (lag)]) + prior;
        if (score > bestScore)
        {
            bestScore = score;
            best = lag;
        }
    }
    return bpmOf (best);
}

} // namespace ictus
