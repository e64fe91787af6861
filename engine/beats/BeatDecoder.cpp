#include "beats/BeatDecoder.h"

#include "ictus/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace ictus
{
namespace
{
constexpr double minusInf = -std::numeric_limits<double>::infinity();

/** The activation at a fractional frame, linearly interpolated, clamped into (0, 1). */
double activationAt (const std::vector<float>& a, double frame)
{
    const auto i = std::size_t (std::clamp (frame, 0.0, double (a.size() - 1)));
    const double w = std::clamp (frame - double (i), 0.0, 1.0);
    const double v = i + 1 < a.size() ? (1.0 - w) * a[i] + w * a[i + 1] : a[i];
    return std::clamp (v, 1e-6, 1.0 - 1e-6);
}

/** The periods (in substeps) the decoder may hold, and the log probability of going from one to another. */
struct PeriodModel
{
    int shortest = 0;
    std::vector<int> periods;
    std::vector<std::vector<std::pair<int, double>>> into; ///< per target period: (source index, log p)
    std::vector<double> prior;                             ///< per period: the log prior a beat at it pays

    PeriodModel (const BeatDecoderOptions& o)
    {
        const double rate = o.fps * o.substeps;
        check (o.minBpm > 0 && o.maxBpm > o.minBpm && o.substeps >= 1 && o.beatShare > 1 && o.preferredBpm > 0
                   && o.preferredOctaves >= 0,
               "beat decoder: needs 0 < minBpm < maxBpm, substeps >= 1, beatShare > 1, preferredBpm > 0 and "
               "preferredOctaves >= 0");
        shortest = std::max (2, int (std::floor (60.0 * rate / o.maxBpm)));
        for (int p = shortest; p <= int (std::ceil (60.0 * rate / o.minBpm)); ++p)
            periods.push_back (p);
        into.resize (periods.size());
        for (int p : periods)
        {
            const double octaves =
                o.preferredOctaves > 0 ? std::log2 (60.0 * rate / p / o.preferredBpm) / o.preferredOctaves : 0.0;
            prior.push_back (-0.5 * octaves * octaves);
        }
        for (std::size_t from = 0; from < periods.size(); ++from)
        {
            const auto cost = [&] (int to) { return o.tempoChange * std::abs (double (to) / periods[from] - 1.0); };
            double norm = 0.0; // log sum_p exp(-cost), paid per beat only when normalized
            if (o.normalizedTempoChange)
                norm = std::log (std::accumulate (periods.begin(), periods.end(), 0.0,
                                                  [&] (double sum, int to) { return sum + std::exp (-cost (to)); }));
            for (std::size_t to = 0; to < periods.size(); ++to)
            {
                const double logP = -cost (periods[to]) - norm;
                if (logP > -20.0) // beyond: negligible, and skipping it keeps the decoder linear in practice
                    into[to].push_back ({ int (from), logP });
            }
        }
    }
};
} // namespace

std::vector<double> decodeBeats (const std::vector<float>& activation, const BeatDecoderOptions& o)
{
    const PeriodModel model (o);
    if (activation.size() < 2)
        return {};
    const std::size_t count = model.periods.size();
    std::vector<std::size_t> first (count + 1, 0); // state (period k, position q) at first[k] + q
    for (std::size_t k = 0; k < count; ++k)
        first[k + 1] = first[k] + std::size_t (model.periods[k]);
    const auto steps = std::size_t ((activation.size() - 1) * std::size_t (o.substeps) + 1);
    std::vector<double> score (first[count], -std::log (double (first[count]))), next (first[count]);
    std::vector<uint8_t> back (steps * count); // the period a beat's state came from (index < 256)
    check (count < 256, "beat decoder: too many periods; raise minBpm or lower substeps");
    for (std::size_t s = 0; s < steps; ++s)
    {
        const double a = activationAt (activation, double (s) / o.substeps);
        const double beat = std::log (a), other = std::log ((1.0 - a) / (o.beatShare - 1.0));
        for (std::size_t k = 0; k < count; ++k)
        {
            double best = minusInf;
            for (const auto& [from, logP] : model.into[k])
                if (const double v = score[first[std::size_t (from) + 1] - 1] + logP; v > best)
                {
                    best = v;
                    back[s * count + k] = uint8_t (from);
                }
            next[first[k]] = best + beat + model.prior[k];
            for (std::size_t q = first[k] + 1; q < first[k + 1]; ++q)
                next[q] = score[q - 1] + other;
        }
        std::swap (score, next);
    }
    auto state = std::size_t (std::max_element (score.begin(), score.end()) - score.begin());
    std::size_t k = std::size_t (std::upper_bound (first.begin(), first.end(), state) - first.begin()) - 1;
    std::vector<double> beats;
    for (std::size_t s = steps; s-- > 0;)
    {
        const std::size_t q = state - first[k];
        if (q > 0)
        {
            --state;
            continue;
        }
        beats.push_back (double (s) / o.substeps / o.fps);
        k = back[s * count + k];
        state = first[k + 1] - 1;
    }
    std::reverse (beats.begin(), beats.end());
    return beats;
}

BeatGrid decodeBars (std::vector<double> beatSeconds, const std::vector<float>& downbeat, double fps,
                     const BarDecoderOptions& o)
{
    BeatGrid grid;
    grid.seconds = std::move (beatSeconds);
    if (grid.seconds.empty() || downbeat.empty())
        return grid;
    check (! o.meters.empty() && o.meterChange > 0 && o.meterChange < 1,
           "bar decoder: needs meters and 0 < meterChange < 1");
    std::vector<std::pair<int, int>> states; // (meter, index in bar)
    for (int m : o.meters)
        for (int i = 0; i < m; ++i)
            states.push_back ({ m, i });
    const std::size_t n = grid.seconds.size(), count = states.size();
    std::vector<double> score (count, 0.0), next (count);
    std::vector<int> back (n * count, -1);
    const double stay = std::log (1.0 - o.meterChange),
                 change = std::log (o.meterChange / std::max<std::size_t> (1, o.meters.size() - 1));
    std::vector<double> at (n);
    for (std::size_t b = 0; b < n; ++b)
    {
        const double frame = grid.seconds[b] * fps;
        at[b] = std::clamp (std::max ({ activationAt (downbeat, frame - 1), activationAt (downbeat, frame),
                                        activationAt (downbeat, frame + 1) }),
                            1.0e-6, 1.0 - 1.0e-6);
    }
    double mean = 0.5;
    if (o.relative)
        mean = std::accumulate (at.begin(), at.end(), 0.0) / double (n);
    for (std::size_t b = 0; b < n; ++b)
    {
        const double d = at[b], onDownbeat = std::log (d / mean), offDownbeat = std::log ((1.0 - d) / (1.0 - mean));
        for (std::size_t to = 0; to < count; ++to)
        {
            double best = b == 0 ? 0.0 : minusInf;
            for (std::size_t from = 0; b > 0 && from < count; ++from)
            {
                const auto [m, i] = states[from];
                const bool follows =
                    states[to].first == m ? states[to].second == (i + 1) % m : i == m - 1 && states[to].second == 0;
                const double v =
                    follows ? score[from] + (states[to].first == m ? (i == m - 1 ? stay : 0.0) : change) : minusInf;
                if (v > best)
                {
                    best = v;
                    back[b * count + to] = int (from);
                }
            }
            next[to] = best + (states[to].second == 0 ? onDownbeat : offDownbeat)
                       - (states[to].first == o.preferredMeter ? 0.0 : o.preference);
        }
        std::swap (score, next);
    }
    auto state = int (std::max_element (score.begin(), score.end()) - score.begin());
    grid.indexInBar.assign (n, 0);
    grid.beatsPerBar.assign (n, 0);
    for (std::size_t b = n; b-- > 0;)
    {
        grid.beatsPerBar[b] = states[std::size_t (state)].first;
        grid.indexInBar[b] = states[std::size_t (state)].second;
        state = b > 0 ? back[b * count + std::size_t (state)] : state;
    }
    return grid;
}

} // namespace ictus
