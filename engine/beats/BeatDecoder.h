#pragma once

#include "ictus/Types.h"

#include <vector>

// Beats and bars from a beat network's activations, by Viterbi decoding of a bar-pointer-like hidden Markov
// model (after Krebs, Boeck and Widmer 2015, as madmom's DBNBeatTracker and BarTracker do): the state is the beat
// period and the position in the beat, so the tempo may change from beat to beat, unlike librosa's tracker, which
// keeps one tempo for the whole piece.

namespace ictus
{

/** Settings of the beat decoder. */
struct BeatDecoderOptions
{
    double fps = layout::motionFps; ///< activation frames per second
    int substeps = 3;               ///< positions per activation frame (periods in 1/90 s at 30 fps)
    double minBpm = 40.0, maxBpm = 210.0;
    double tempoChange = 80.0; ///< period change from one beat to the next costs exp(-tempoChange |ratio - 1|);
                               ///< 80 with the tempo prior below: on 31 real recordings, 1 switch of metrical level
                               ///< of 8 s or more (30 without the prior: 6), synthetic F unchanged (docs/beats)
    double beatShare = 16.0;   ///< a non-beat position observes (1 - activation) / (beatShare - 1)
    bool normalizedTempoChange = false; ///< true: each beat also pays log sum_p exp(-tempoChange |p / period - 1|)
                                        ///< (madmom's normalized transitions), a cost per beat that halved the tempo
                                        ///< of real music whose off-beats the network marks only weakly
    double preferredBpm = 100.0;        ///< centre of the tempo prior: the level a conductor beats (about 50-150 BPM)
    double preferredOctaves = 0.5; ///< its width: each beat pays 0.5 (log2 (bpm / preferredBpm) / preferredOctaves)^2
                                   ///< (fast duple music goes in two; 0: no prior, every tempo alike)
};

/** The beat times (seconds, ascending) of beat activations in [0, 1] at options.fps: the most likely path
    through the states (period, position in the beat); a beat wherever the path starts a beat. At least two
    frames are needed for any beat. */
std::vector<double> decodeBeats (const std::vector<float>& activation, const BeatDecoderOptions& options = {});

/** Settings of the bar decoder. */
struct BarDecoderOptions
{
    std::vector<int> meters { 2, 3, 4, 6 }; ///< the conducted beats per bar that may occur
    double meterChange = 0.02;              ///< the probability that a bar starts in another meter
    bool relative = true;                   ///< observe each beat's downbeat activation relative to the piece's mean,
                                            ///< so that even activations (no accents) favour no meter; false: the
                                            ///< activation as it is, under which they favour the longest meter when low
    int preferredMeter = 4;                 ///< where the activations do not tell, the meter chosen
    double preference = 0.02;               ///< log-probability per beat that another meter pays (weak: one real
                                            ///< downbeat outweighs a bar's worth of it)
};

/** The beats' places in their bars from downbeat activations at fps: Viterbi over (beats per bar, index in bar),
    each beat observing the downbeat activation at its time (the largest within +-1 frame). Returns the grid with
    indexInBar and beatsPerBar filled (none without beats). */
BeatGrid decodeBars (std::vector<double> beatSeconds, const std::vector<float>& downbeat,
                     double fps = layout::motionFps, const BarDecoderOptions& options = {});

} // namespace ictus
