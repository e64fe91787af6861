// The generator's own checks over many clips (beat ceiling, bone lengths, frame bounds) and the docs pictures.
// Usage: synth_report [clips=200] [pictureDir=docs/synth]
#include "SynthPictures.h"

#include "synth/Conductor.h"
#include "synth/Random.h"
#include "synth/SynthData.h"
#include "synth/Truth.h"

#include "data/Skeleton.h"
#include "metrics/BeatConsistency.h"
#include "metrics/Beats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

using namespace ictus;
using namespace ictus::synth;

namespace
{

struct Stats
{
    std::vector<double> bc, bcReverse, bcClean, boneP50, boneP95, cleanBoneMax;
    float lo = 1, hi = 0;
};

double percentile (std::vector<double> v, double p)
{
    std::sort (v.begin(), v.end());
    return v.empty() ? 0.0 : v[std::min (v.size() - 1, std::size_t (p * double (v.size())))];
}

double mean (const std::vector<double>& v) { return std::accumulate (v.begin(), v.end(), 0.0) / double (std::max<std::size_t> (1, v.size())); }

/** Relative deviations |len / mean - 1| of every drawn limb in every frame. */
std::vector<double> boneDeviations (const Motion& m)
{
    const auto lengths = skeleton::boneLengths (m);
    const std::size_t limbs = skeleton::drawnLimbs.size();
    std::vector<double> dev;
    for (std::size_t l = 0; l < limbs; ++l)
    {
        double sum = 0;
        for (int f = 0; f < m.frames; ++f)
            sum += lengths[std::size_t (f) * limbs + l];
        for (int f = 0; f < m.frames; ++f)
            dev.push_back (std::abs (lengths[std::size_t (f) * limbs + l] / (sum / m.frames) - 1));
    }
    return dev;
}

void measure (uint64_t seed, Stats& s)
{
    const uint64_t clip = clipSeed (seed, "train", 0);
    const Score score = composeScore (mixSeed (clip + 1));
    const ConductorStyle style = drawConductorStyle (mixSeed (clip + 3));
    const Motion m = conductScore (score, style, mixSeed (clip + 4));
    const Motion clean = conductScore (score, style, mixSeed (clip + 4), false);
    const auto beats = trueBeats (score);
    const auto bc = beatConsistencyCorrected (beats, motionBeats (m).seconds);
    if (bc.musicToMotion.defined)
        s.bc.push_back (bc.musicToMotion.score);
    if (bc.motionToMusic.defined)
        s.bcReverse.push_back (bc.motionToMusic.score);
    s.bcClean.push_back (beatAlignment (beats, motionBeats (clean).seconds, 0.1).score);
    const auto dev = boneDeviations (m);
    s.boneP50.push_back (percentile (dev, 0.5));
    s.boneP95.push_back (percentile (dev, 0.95));
    const auto cleanDev = boneDeviations (clean);
    s.cleanBoneMax.push_back (*std::max_element (cleanDev.begin(), cleanDev.end()));
    for (float v : m.xy)
    {
        s.lo = std::min (s.lo, v);
        s.hi = std::max (s.hi, v);
    }
}

void pictures (const std::string& dir)
{
    const uint64_t clip = clipSeed (2, "train", 0);
    const Score score = composeScore (mixSeed (clip + 1));
    const ConductorStyle style = drawConductorStyle (mixSeed (clip + 3));
    const Motion m = conductScore (score, style, mixSeed (clip + 4));
    const auto beats = trueBeats (score);
    double from = beats.empty() ? 0.0 : std::floor (beats.front());
    drawFrames (m, { int (from * 30) + 30, int (from * 30) + 45, int (from * 30) + 60, int (from * 30) + 75 }, dir + "/frames.png");
    char title[160];
    const auto bc = beatAlignment (beats, motionBeats (m).seconds, 0.1);
    std::snprintf (title, sizeof title, "%s, first meter %d/%d, BC(true beats) = %.2f", score.key.c_str(),
                   score.meters.empty() ? 4 : score.meters.front().numerator, score.meters.empty() ? 4 : score.meters.front().denominator, bc.score);
    drawTrajectory (m, beats, motionBeats (m).seconds, from, from + 8, title, dir + "/trajectory.png");
    for (uint64_t k = 3; k < 5; ++k)
    {
        const uint64_t c = clipSeed (k, "train", 0);
        const Score sc = composeScore (mixSeed (c + 1));
        const Motion mo = conductScore (sc, drawConductorStyle (mixSeed (c + 3)), mixSeed (c + 4));
        const auto b = trueBeats (sc);
        const double start = b.empty() ? 0.0 : std::floor (b[b.size() / 2]);
        std::snprintf (title, sizeof title, "clip seed %llu, %s", (unsigned long long) k, sc.key.c_str());
        drawTrajectory (mo, b, motionBeats (mo).seconds, start, start + 8, title, dir + "/trajectory_" + std::to_string (k) + ".png");
    }
}

} // namespace

int main (int argc, char** argv)
{
    const int clips = argc > 1 ? std::stoi (argv[1]) : 200;
    const std::string dir = argc > 2 ? argv[2] : "docs/synth";
    Stats s;
    for (int i = 0; i < clips; ++i)
        measure (uint64_t (i), s);
    std::printf ("clips: %d (60 s each, dataset seeds 0..%d, train/0)\n", clips, clips - 1);
    std::printf ("BC seconds (music->motion, sigma 0.1 s), noisy motion: mean %.3f, p10 %.3f, p50 %.3f, p90 %.3f\n", mean (s.bc),
                 percentile (s.bc, 0.1), percentile (s.bc, 0.5), percentile (s.bc, 0.9));
    std::printf ("BC seconds (motion->music): mean %.3f\n", mean (s.bcReverse));
    std::printf ("BC seconds without pose noise: mean %.3f\n", mean (s.bcClean));
    std::printf ("bone length |len/mean - 1| (12 drawn limbs, noisy): median over clips of p50 %.4f, of p95 %.4f; worst clip p95 %.4f\n",
                 percentile (s.boneP50, 0.5), percentile (s.boneP95, 0.5), percentile (s.boneP95, 1.0));
    std::printf ("bone length, clean motion: worst frame over all clips %.4f\n", percentile (s.cleanBoneMax, 1.0));
    std::printf ("value range: [%.4f, %.4f]\n", s.lo, s.hi);
    pictures (dir);
    std::printf ("pictures written to %s\n", dir.c_str());
    return 0;
}
