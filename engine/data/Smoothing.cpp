#include "data/Smoothing.h"
#include "ictus/Error.h"
#include "data/Skeleton.h"

#include <cmath>
#include <string>

namespace ictus::smoothing
{

namespace
{
void checkArguments (int window, int polyorder)
{
    check (window > 0 && window % 2 == 1,
           "Savitzky-Golay window must be a positive odd number, got " + std::to_string (window));
    check (polyorder >= 0 && polyorder < window, "Savitzky-Golay polyorder must be in [0, window), got "
                                                     + std::to_string (polyorder) + " for window "
                                                     + std::to_string (window));
}

/** Solves the symmetric positive definite system g x = b in place (Cholesky; n is at most a few dozen). */
std::vector<double> solveSpd (std::vector<double> g, std::vector<double> b, int n)
{
    for (int j = 0; j < n; ++j)
    {
        double d = g[std::size_t (j * n + j)];
        for (int k = 0; k < j; ++k)
            d -= g[std::size_t (j * n + k)] * g[std::size_t (j * n + k)];
        d = std::sqrt (d);
        g[std::size_t (j * n + j)] = d;
        for (int i = j + 1; i < n; ++i)
        {
            double s = g[std::size_t (i * n + j)];
            for (int k = 0; k < j; ++k)
                s -= g[std::size_t (i * n + k)] * g[std::size_t (j * n + k)];
            g[std::size_t (i * n + j)] = s / d;
        }
    }
    for (int i = 0; i < n; ++i)
    {
        for (int k = 0; k < i; ++k)
            b[std::size_t (i)] -= g[std::size_t (i * n + k)] * b[std::size_t (k)];
        b[std::size_t (i)] /= g[std::size_t (i * n + i)];
    }
    for (int i = n - 1; i >= 0; --i)
    {
        for (int k = i + 1; k < n; ++k)
            b[std::size_t (i)] -= g[std::size_t (k * n + i)] * b[std::size_t (k)];
        b[std::size_t (i)] /= g[std::size_t (i * n + i)];
    }
    return b;
}

/** The scaled Vandermonde matrix, window x (polyorder + 1), on u in [-1, 1] (well conditioned). */
std::vector<double> vandermonde (int window, int polyorder)
{
    const int half = window / 2, cols = polyorder + 1;
    std::vector<double> v (std::size_t (window * cols));
    for (int j = 0; j < window; ++j)
    {
        const double u = half > 0 ? double (j - half) / half : 0.0;
        double p = 1.0;
        for (int k = 0; k < cols; ++k, p *= u)
            v[std::size_t (j * cols + k)] = p;
    }
    return v;
}

void smoothInPlace (double* x, std::size_t n, std::size_t step, const std::vector<double>& projection, int window)
{
    const int half = window / 2;
    const auto* centre = &projection[std::size_t (half * window)];
    std::vector<double> in (n), out (n);
    for (std::size_t i = 0; i < n; ++i)
        in[i] = x[i * step];
    for (std::size_t i = std::size_t (half); i + std::size_t (half) < n; ++i)
    {
        double s = 0.0;
        for (int j = 0; j < window; ++j)
            s += centre[j] * in[i - std::size_t (half) + std::size_t (j)];
        out[i] = s;
    }
    const std::size_t last = n - std::size_t (window);
    for (int i = 0; i < half; ++i)
    {
        double head = 0.0, tail = 0.0;
        const auto* rowHead = &projection[std::size_t (i * window)];
        const auto* rowTail = &projection[std::size_t ((window - half + i) * window)];
        for (int j = 0; j < window; ++j)
        {
            head += rowHead[j] * in[std::size_t (j)];
            tail += rowTail[j] * in[last + std::size_t (j)];
        }
        out[std::size_t (i)] = head;
        out[n - std::size_t (half) + std::size_t (i)] = tail;
    }
    for (std::size_t i = 0; i < n; ++i)
        x[i * step] = out[i];
}

/** The window actually used for a sequence of n samples (see savgolFilter), or 0 for "leave unchanged". */
int effectiveWindow (std::size_t n, int window, int polyorder)
{
    int w = int (std::min<std::size_t> (std::size_t (window), n));
    if (w % 2 == 0)
        --w;
    return w > polyorder ? w : 0;
}
} // namespace

std::vector<double> savgolProjection (int window, int polyorder)
{
    checkArguments (window, polyorder);
    const int cols = polyorder + 1;
    const auto v = vandermonde (window, polyorder);
    std::vector<double> gram (std::size_t (cols * cols), 0.0);
    for (int j = 0; j < window; ++j)
        for (int a = 0; a < cols; ++a)
            for (int b = 0; b < cols; ++b)
                gram[std::size_t (a * cols + b)] += v[std::size_t (j * cols + a)] * v[std::size_t (j * cols + b)];
    std::vector<double> projection (std::size_t (window * window));
    for (int i = 0; i < window; ++i)
    {
        const auto w = solveSpd (gram, std::vector<double> (v.begin() + i * cols, v.begin() + (i + 1) * cols), cols);
        for (int j = 0; j < window; ++j)
        {
            double s = 0.0;
            for (int k = 0; k < cols; ++k)
                s += w[std::size_t (k)] * v[std::size_t (j * cols + k)];
            projection[std::size_t (i * window + j)] = s;
        }
    }
    return projection;
}

std::vector<double> savgolCoefficients (int window, int polyorder)
{
    const auto p = savgolProjection (window, polyorder);
    const auto centre = p.begin() + (window / 2) * window;
    return std::vector<double> (centre, centre + window);
}

std::vector<double> savgolFilter (const std::vector<double>& x, int window, int polyorder)
{
    checkArguments (window, polyorder);
    auto out = x;
    const int w = effectiveWindow (x.size(), window, polyorder);
    if (w > 0)
        smoothInPlace (out.data(), out.size(), 1, savgolProjection (w, polyorder), w);
    return out;
}

Motion smoothMotion (const Motion& motion, int window, int polyorder)
{
    checkArguments (window, polyorder);
    skeleton::checkMotion (motion, "smoothMotion");
    const int w = effectiveWindow (std::size_t (motion.frames), window, polyorder);
    if (w == 0)
        return motion;
    const auto projection = savgolProjection (w, polyorder);
    std::vector<double> xy (motion.xy.begin(), motion.xy.end());
    const std::size_t step = std::size_t (layout::joints) * 2;
    for (std::size_t channel = 0; channel < step; ++channel)
        smoothInPlace (xy.data() + channel, std::size_t (motion.frames), step, projection, w);
    return Motion { motion.frames, std::vector<float> (xy.begin(), xy.end()) };
}

} // namespace ictus::smoothing
