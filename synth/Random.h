#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace ictus::synth
{

/** SplitMix64 step: mixes a 64-bit value into a well-spread one (used to derive independent seeds). */
inline uint64_t mixSeed (uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

/** A small, portable random source (xoshiro256**): same numbers on every platform and standard library. */
class Random
{
public:
    /** A generator seeded from one 64-bit value. */
    explicit Random (uint64_t seed)
    {
        for (auto& s : state)
            s = seed = mixSeed (seed);
    }

    /** The next 64 random bits. */
    uint64_t next()
    {
        const uint64_t result = rotl (state[1] * 5, 7) * 9;
        const uint64_t t = state[1] << 17;
        state[2] ^= state[0];
        state[3] ^= state[1];
        state[1] ^= state[2];
        state[0] ^= state[3];
        state[2] ^= t;
        state[3] = rotl (state[3], 45);
        return result;
    }

    /** Uniform in [0, 1). */
    double uniform() { return double (next() >> 11) * 0x1.0p-53; }

    /** Uniform in [lo, hi). */
    double uniform (double lo, double hi) { return lo + (hi - lo) * uniform(); }

    /** Log-uniform in [lo, hi) (lo, hi > 0). */
    double logUniform (double lo, double hi) { return lo * std::exp (std::log (hi / lo) * uniform()); }

    /** Uniform integer in [lo, hi] inclusive. */
    int integer (int lo, int hi) { return lo + int (next() % uint64_t (hi - lo + 1)); }

    /** True with probability p. */
    bool chance (double p) { return uniform() < p; }

    /** Standard normal (Box-Muller). */
    double normal()
    {
        const double u = 1.0 - uniform();
        return std::sqrt (-2.0 * std::log (u)) * std::cos (6.283185307179586 * uniform());
    }

    /** Normal with a mean and standard deviation. */
    double normal (double mean, double sd) { return mean + sd * normal(); }

    /** An index drawn with the given (non-negative) weights. */
    int weighted (const std::vector<double>& weights)
    {
        double total = 0;
        for (double w : weights)
            total += w;
        double r = uniform() * total;
        for (std::size_t i = 0; i < weights.size(); ++i)
            if ((r -= weights[i]) < 0)
                return int (i);
        return int (weights.size()) - 1;
    }

    /** A uniformly chosen element. */
    template<typename T>
    const T& pick (const std::vector<T>& items)
    {
        return items[std::size_t (integer (0, int (items.size()) - 1))];
    }

    /** An independent generator for a named sub-task (derived, so adding draws here does not shift it). */
    Random fork (uint64_t salt) { return Random (mixSeed (next() ^ mixSeed (salt))); }

private:
    static uint64_t rotl (uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    uint64_t state[4] {};
};

} // namespace ictus::synth
