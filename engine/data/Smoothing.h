#pragma once

#include "ictus/Types.h"

#include <vector>

/** Savitzky-Golay smoothing as scipy.signal.savgol_filter (mode 'interp'), torch-free (spec §8: window 19, order 5). */
namespace ictus::smoothing
{

/** The reference renderer's window length (§8). */
constexpr int defaultWindow = 19;

/** The reference renderer's polynomial order (§8). */
constexpr int defaultPolyorder = 5;

/** The window-centre smoothing coefficients (scipy savgol_coeffs(window, polyorder)); window odd, polyorder <
    window. */
std::vector<double> savgolCoefficients (int window, int polyorder);

/** The window x window least-squares projection: row i maps the window's samples to the fitted value at position i. */
std::vector<double> savgolProjection (int window, int polyorder);

/**
 * Smooths one sequence exactly as scipy's savgol_filter(x, window, polyorder) with mode 'interp': the centred
 * filter inside, the polynomial fitted to the first / last window samples at the edges. A sequence shorter than
 * the window (where scipy raises) uses the largest odd window that fits; when that is not above polyorder the
 * sequence is returned unchanged (a polynomial of that order passes through every sample).
 */
std::vector<double> savgolFilter (const std::vector<double>& x, int window = defaultWindow,
                                  int polyorder = defaultPolyorder);

/** Smooths every joint and axis of a motion over time (the reference's smooth_motion before rendering). */
Motion smoothMotion (const Motion& motion, int window = defaultWindow, int polyorder = defaultPolyorder);

} // namespace ictus::smoothing
