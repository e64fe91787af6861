#pragma once

// Internal to ictus_synth: the RBJ-cookbook biquads shared by the recording chain, the room and the mastering.

#include <algorithm>
#include <cmath>
#include <vector>

namespace ictus::synth::detail
{

constexpr double pi = 3.141592653589793;

/** An RBJ-cookbook biquad (direct form I) on one channel. */
struct Biquad
{
    double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;

    /** Filters x in place from a zero state. */
    void run (std::vector<float>& x) const
    {
        double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
        for (float& v : x)
        {
            const double y = b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            x2 = x1;
            x1 = v;
            y2 = y1;
            y1 = y;
            v = float (y);
        }
    }

    /** The filter normalized by a0. */
    static Biquad make (double b0, double b1, double b2, double a0, double a1, double a2)
    {
        return { b0 / a0, b1 / a0, b2 / a0, a1 / a0, a2 / a0 };
    }
};

/** A shelf of slope 1 (low, or high when `high`) at hz with a gain in dB. */
inline Biquad shelf (double hz, double db, double rate, bool high)
{
    const double A = std::pow (10.0, db / 40.0), w = 2 * pi * hz / rate, c = std::cos (w);
    const double alpha = std::sin (w) / 2 * std::sqrt (2.0), s = 2 * std::sqrt (A) * alpha;
    const double k = high ? -1.0 : 1.0;
    return Biquad::make (A * ((A + 1) - k * (A - 1) * c + s), k * 2 * A * ((A - 1) - k * (A + 1) * c),
                         A * ((A + 1) - k * (A - 1) * c - s), (A + 1) + k * (A - 1) * c + s,
                         -k * 2 * ((A - 1) + k * (A + 1) * c), (A + 1) + k * (A - 1) * c - s);
}

/** A peaking band. */
inline Biquad peaking (double hz, double q, double db, double rate)
{
    const double A = std::pow (10.0, db / 40.0), w = 2 * pi * hz / rate, alpha = std::sin (w) / (2 * q),
                 c = std::cos (w);
    return Biquad::make (1 + alpha * A, -2 * c, 1 - alpha * A, 1 + alpha / A, -2 * c, 1 - alpha / A);
}

/** A second-order low-pass (high-pass when `high`) of quality q (Butterworth by default). */
inline Biquad pass (double hz, double rate, bool high, double q = 0.7071)
{
    const double w = 2 * pi * std::min (hz, 0.45 * rate) / rate, alpha = std::sin (w) / (2 * q), c = std::cos (w);
    const double g = high ? (1 + c) / 2 : (1 - c) / 2;
    return Biquad::make (g, high ? -2 * g : 2 * g, g, 1 + alpha, -2 * c, 1 - alpha);
}

/** A Linkwitz-Riley low-pass (high-pass when `high`) of order 4 (two Butterworth sections) or 8 (two 4th-order
    Butterworth filters, 48 dB per octave), -6 dB at hz. */
inline void linkwitzRiley (std::vector<float>& x, double hz, double rate, bool high, int order = 4)
{
    const std::vector<double> qs = order == 8 ? std::vector<double> { 0.5411961001461971, 1.3065629648763766 }
                                              : std::vector<double> { 0.7071067811865476 };
    for (int twice = 0; twice < 2; ++twice)
        for (double q : qs)
            pass (hz, rate, high, q).run (x);
}

} // namespace ictus::synth::detail
