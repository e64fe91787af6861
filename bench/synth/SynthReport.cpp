// The generator's own checks over many clips (beat ceiling, bone lengths, frame bounds) and the docs pictures.
// Usage: synth_report [clips=200] [pictureDir=docs/synth, - for none] [renderedClips=0] [exampleFolder]
#include "SynthPictures.h"

#include "synth/Conductor.h"
#include "synth/Random.h"
#include "synth/SynthData.h"
#include "synth/Truth.h"

#include "data/Skeleton.h"
#include "metrics/BeatConsistency.h"
#include "beats/Beats.h"
#include "metrics/MotionBeats.h"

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

double mean (const std::vector<double>& v)
{
    return std::accumulate (v.begin(), v.end(), 0.0) / double (std::max<std::size_t> (1, v.size()));
}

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

/** The first clip (dataset seed order) with a loud tutti where the left hand mirrors the right. */
uint64_t findMirroringClip (double& at)
{
    for (uint64_t k = 0; k < 200; ++k)
        for (const Beat& b : composeScore (mixSeed (clipSeed (k, "train", 0) + 1)).beats)
            if (b.left == LeftHand::mirror && b.index == 0 && b.time > 3 && b.time < 50)
            {
                at = b.time + 2.0;
                return k;
            }
    at = 10;
    return 0;
}

void pictures (const std::string& dir)
{
    double at = 0;
    const uint64_t k = findMirroringClip (at);
    const SynthClip clip = generateClip (clipSeed (k, "train", 0));
    const Motion& m = clip.motion;
    const auto beats = trueBeats (clip.score);
    std::vector<int> frames;
    for (int i = 0; i < 5; ++i)
        frames.push_back (int (at * 30) + 6 * i);
    drawFrames (m, frames, dir + "/frames.png");
    char title[160];
    const auto bc = beatAlignment (beats, motionBeats (m).seconds, 0.1);
    std::snprintf (title, sizeof title, "dataset seed %llu train/0, %s, BC(true beats) = %.2f", (unsigned long long) k,
                   clip.score.key.c_str(), bc.score);
    drawTrajectory (m, beats, motionBeats (m).seconds, at - 4, at + 4, title, dir + "/trajectory.png");
    drawMel (clip.mel, beats, at - 4, at + 4, dir + "/mel.png");
    std::printf ("pictures: dataset seed %llu train/0 around %.1f s\n", (unsigned long long) k, at);
    for (uint64_t s = 3; s < 5; ++s)
    {
        const uint64_t c = clipSeed (s, "train", 0);
        const Score sc = composeScore (mixSeed (c + 1));
        const Motion mo = conductScore (sc, drawConductorStyle (mixSeed (c + 3)), mixSeed (c + 4));
        const auto b = trueBeats (sc);
        const double start = b.empty() ? 0.0 : std::floor (b[b.size() / 2]);
        std::snprintf (title, sizeof title, "dataset seed %llu train/0, %s", (unsigned long long) s, sc.key.c_str());
        drawTrajectory (mo, b, motionBeats (mo).seconds, start, start + 8, title,
                        dir + "/trajectory_" + std::to_string (s) + ".png");
    }
}

} // namespace

/** How well the reference's music beat tracker (librosa beat_track on the mel) finds the true beats of rendered
    clips. */
void audioBeats (int clips)
{
    std::vector<double> found, precise, motionVsTracked;
    for (int i = 0; i < clips; ++i)
    {
        const SynthClip clip = generateClip (clipSeed (uint64_t (i), "train", 0));
        const auto truth = trueBeats (clip.score);
        const auto tracked = musicBeats (clip.mel).seconds;
        const auto bc = beatConsistencyCorrected (truth, tracked);
        if (bc.musicToMotion.defined)
            found.push_back (bc.musicToMotion.score);
        if (bc.motionToMusic.defined)
            precise.push_back (bc.motionToMusic.score);
        const auto m = beatAlignment (tracked, motionBeats (clip.motion).seconds, 0.1);
        if (m.defined)
            motionVsTracked.push_back (m.score);
    }
    std::printf ("rendered clips: %d; librosa-style beat_track on the mel vs true beats (sigma 0.1 s): true->tracked "
                 "%.3f, tracked->true %.3f\n",
                 clips, mean (found), mean (precise));
    std::printf ("ground-truth motion vs tracked music beats (the BC protocol of spec 7, in seconds): %.3f\n",
                 mean (motionVsTracked));
}

int main (int argc, char** argv)
{
    const int clips = argc > 1 ? std::stoi (argv[1]) : 200;
    const std::string dir = argc > 2 ? argv[2] : "docs/synth";
    const int rendered = argc > 3 ? std::stoi (argv[3]) : 0;
    if (argc > 4) // one example folder (with audio.wav) for a look at the files
        writeClip (generateClip (clipSeed (0, "train", 0)), argv[4], true);
    Stats s;
    for (int i = 0; i < clips; ++i)
        measure (uint64_t (i), s);
    std::printf ("clips: %d (60 s each, dataset seeds 0..%d, train/0)\n", clips, clips - 1);
    std::printf ("BC seconds (music->motion, sigma 0.1 s), noisy motion: mean %.3f, p10 %.3f, p50 %.3f, p90 %.3f\n",
                 mean (s.bc), percentile (s.bc, 0.1), percentile (s.bc, 0.5), percentile (s.bc, 0.9));
    std::printf ("BC seconds (motion->music): mean %.3f\n", mean (s.bcReverse));
    std::printf ("BC seconds without pose noise: mean %.3f\n", mean (s.bcClean));
    std::printf ("bone length |len/mean - 1| (12 drawn limbs, noisy): median over clips of p50 %.4f, of p95 %.4f; "
                 "worst clip p95 %.4f\n",
                 percentile (s.boneP50, 0.5), percentile (s.boneP95, 0.5), percentile (s.boneP95, 1.0));
    std::printf ("bone length, clean motion: worst frame over all clips %.4f\n", percentile (s.cleanBoneMax, 1.0));
    std::printf ("value range: [%.4f, %.4f]\n", s.lo, s.hi);
    if (rendered > 0)
        audioBeats (rendered);
    if (dir != "-")
    {
        pictures (dir);
        std::printf ("pictures written to %s\n", dir.c_str());
    }
    return 0;
}
