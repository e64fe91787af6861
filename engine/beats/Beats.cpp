// Music beats (librosa 0.10.0/0.10.1 onset_strength + beat_track semantics) and motion beats (spec §7, §11).
#include "beats/Beats.h"

#include "ictus/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ictus
{
namespace
{

/** The beat period in frames: Python round(60 * frameRate / bpm) (ties to even, like std::nearbyint). */
int beatPeriod (double bpm, double frameRate)
{
    check (bpm > 0.0 && std::isfinite (bpm), "beat_track: bpm must be strictly positive and finite");
    const int period = int (std::nearbyint (60.0 * frameRate / bpm));
    check (period >= 1, "beat_track: the tempo is too fast for the frame rate (period below one frame)");
    return period;
}

/** librosa __normalize_onsets: divide by the sample std (ddof 1) when it is positive. */
std::vector<double> normalizeOnsets (std::vector<double> onsets)
{
    const double n = double (onsets.size());
    if (onsets.size() < 2)
        return onsets;
    const double mean = std::accumulate (onsets.begin(), onsets.end(), 0.0) / n;
    double squares = 0.0;
    for (double v : onsets)
        squares += (v - mean) * (v - mean);
    const double norm = std::sqrt (squares / (n - 1.0));
    if (norm > 0.0)
        for (double& v : onsets)
            v /= norm;
    return onsets;
}

/** scipy.signal.convolve(x, kernel, 'same') for an odd, centred kernel: output as long as x. */
std::vector<double> convolveSame (const std::vector<double>& x, const std::vector<double>& kernel)
{
    const int n = int (x.size()), k = int (kernel.size()), half = (k - 1) / 2;
    std::vector<double> out (x.size(), 0.0);
    for (int t = 0; t < n; ++t)
        for (int j = 0; j < k; ++j)
        {
            const int source = t + half - j;
            if (source >= 0 && source < n)
                out[std::size_t (t)] += x[std::size_t (source)] * kernel[std::size_t (j)];
        }
    return out;
}

/** librosa __beat_local_score: normalized onsets convolved with exp(-0.5 (k * 32 / period)^2), k in [-p, p]. */
std::vector<double> localScore (const std::vector<double>& envelope, int period)
{
    std::vector<double> window (std::size_t (2 * period + 1));
    for (int k = -period; k <= period; ++k)
        window[std::size_t (k + period)] = std::exp (-0.5 * std::pow (k * 32.0 / period, 2.0));
    return convolveSame (normalizeOnsets (envelope), window);
}

/** librosa __beat_track_dp: cumulative score and back-links (negative = no predecessor). */
void beatDynamicProgramme (const std::vector<double>& score, int period, double tightness, std::vector<int>& backlink,
                           std::vector<double>& cumscore)
{
    check (tightness > 0.0, "beat_track: tightness must be strictly positive");
    const int first = -2 * period, last = -int (std::nearbyint (period / 2.0));
    const int length = std::max (0, last - first + 1);
    std::vector<double> txwt (static_cast<std::size_t> (length));
    for (int j = 0; j < length; ++j)
        txwt[std::size_t (j)] = -tightness * std::pow (std::log (-double (first + j) / period), 2.0);
    const double threshold = 0.01 * *std::max_element (score.begin(), score.end());
    const int n = int (score.size());
    backlink.assign (std::size_t (n), -1);
    cumscore.assign (std::size_t (n), 0.0);
    bool firstBeat = true;
    for (int i = 0; i < n; ++i)
    {
        const int start = i + first; // window[0] at frame i
        const int zPad = std::max (0, std::min (-start, length));
        int best = 0;
        double bestValue = -std::numeric_limits<double>::infinity();
        for (int j = 0; j < length; ++j)
        {
            const double value = txwt[std::size_t (j)] + (j >= zPad ? cumscore[std::size_t (start + j)] : 0.0);
            if (value > bestValue)
            {
                bestValue = value;
                best = j;
            }
        }
        cumscore[std::size_t (i)] = score[std::size_t (i)] + (length > 0 ? bestValue : 0.0);
        if (firstBeat && score[std::size_t (i)] < threshold)
            backlink[std::size_t (i)] = -1;
        else
        {
            backlink[std::size_t (i)] = length > 0 ? start + best : -1;
            firstBeat = false;
        }
    }
}

/** librosa __last_beat: the last local maximum of cumscore whose doubled value exceeds the maxima's median;
    -1 when there is none (librosa would raise). */
int lastBeat (const std::vector<double>& cumscore)
{
    const int n = int (cumscore.size());
    std::vector<char> isMax (std::size_t (n), 0);
    std::vector<double> maxima;
    for (int i = 0; i < n; ++i)
    {
        const double prev = cumscore[std::size_t (std::max (0, i - 1))];
        const double next = cumscore[std::size_t (std::min (n - 1, i + 1))];
        isMax[std::size_t (i)] = cumscore[std::size_t (i)] > prev && cumscore[std::size_t (i)] >= next;
        if (isMax[std::size_t (i)])
            maxima.push_back (cumscore[std::size_t (i)]);
    }
    if (maxima.empty())
        return -1;
    std::sort (maxima.begin(), maxima.end());
    const std::size_t m = maxima.size();
    const double median = m % 2 ? maxima[m / 2] : 0.5 * (maxima[m / 2 - 1] + maxima[m / 2]);
    for (int i = n - 1; i >= 0; --i)
        if ((isMax[std::size_t (i)] ? cumscore[std::size_t (i)] * 2.0 : 0.0) > median)
            return i;
    return -1;
}

/** librosa __trim_beats: Hann(5)-smoothed local score at the beats against 0.5 x its RMS (0 without trim);
    keeps beats[first valid : last valid) (the last valid beat is dropped, as librosa 0.10.0 does). */
std::vector<int> trimBeats (const std::vector<double>& score, const std::vector<int>& beats, bool trim)
{
    std::vector<double> atBeats;
    for (int b : beats)
        atBeats.push_back (score[std::size_t (b)]);
    const auto smooth = convolveSame (atBeats, { 0.0, 0.5, 1.0, 0.5, 0.0 }); // scipy.signal.hann(5), symmetric
    double threshold = 0.0;
    if (trim)
    {
        double squares = 0.0;
        for (double v : smooth)
            squares += v * v;
        threshold = 0.5 * std::sqrt (squares / double (smooth.size()));
    }
    int first = -1, last = -1;
    for (int i = 0; i < int (smooth.size()); ++i)
        if (smooth[std::size_t (i)] > threshold)
        {
            first = first < 0 ? i : first;
            last = i;
        }
    if (first < 0)
        return {};
    return std::vector<int> (beats.begin() + first, beats.begin() + last);
}

/** Seconds of each frame index at a frame rate. */
std::vector<double> toSeconds (const std::vector<int>& frames, double frameRate)
{
    std::vector<double> seconds;
    for (int f : frames)
        seconds.push_back (f / frameRate);
    return seconds;
}

} // namespace

std::vector<double> onsetStrength (const float* mel, int frames, int bins)
{
    check (frames >= 0 && bins > 0, "onset_strength: the mel needs at least one bin");
    std::vector<double> env (std::size_t (frames), 0.0);
    for (int t = 3; t < frames; ++t)
    {
        const float* now = mel + std::size_t (t - 2) * std::size_t (bins);
        const float* before = now - bins;
        double sum = 0.0;
        for (int f = 0; f < bins; ++f)
            sum += std::max (0.0, double (now[f]) - double (before[f]));
        env[std::size_t (t)] = sum / bins;
    }
    return env;
}

std::vector<double> onsetStrength (const MelFrames& mel)
{
    check (mel.values.size() == std::size_t (mel.frames) * layout::melBins,
           "onset_strength: the mel holds " + std::to_string (mel.values.size()) + " values, expected frames x 128");
    return onsetStrength (mel.values.data(), mel.frames, layout::melBins);
}

std::vector<int> trackBeats (const std::vector<double>& envelope, double bpm, const BeatTrackerOptions& options)
{
    if (std::none_of (envelope.begin(), envelope.end(), [] (double v) { return v != 0.0; }))
        return {};
    const int period = beatPeriod (bpm, options.frameRate);
    const auto score = localScore (envelope, period);
    std::vector<int> backlink;
    std::vector<double> cumscore;
    beatDynamicProgramme (score, period, options.tightness, backlink, cumscore);
    int beat = lastBeat (cumscore);
    if (beat < 0)
        return {};
    std::vector<int> beats { beat };
    while (backlink[std::size_t (beats.back())] >= 0)
        beats.push_back (backlink[std::size_t (beats.back())]);
    std::reverse (beats.begin(), beats.end());
    return trimBeats (score, beats, options.trim);
}

Beats beatTrack (const std::vector<double>& envelope, const BeatTrackerOptions& options)
{
    Beats beats;
    if (std::none_of (envelope.begin(), envelope.end(), [] (double v) { return v != 0.0; }))
        return beats; // librosa: tempo 0, no beats
    beats.tempo = estimateTempo (envelope, options);
    beats.frames = trackBeats (envelope, beats.tempo, options);
    beats.seconds = toSeconds (beats.frames, options.frameRate);
    return beats;
}

Beats musicBeats (const MelFrames& mel, const BeatTrackerOptions& options)
{
    return beatTrack (onsetStrength (mel), options);
}

} // namespace ictus
