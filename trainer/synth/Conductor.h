#pragma once

#include "synth/Score.h"

#include "core/Types.h"

#include <cstdint>

namespace ictus::synth
{

/** One conductor's personal style and body, drawn at random per clip. */
struct ConductorStyle
{
    double size = 0.16;          ///< beat-pattern size at ff (normalized units)
    double dynamicRange = 0.7;   ///< how much the pattern shrinks towards pp (0 = not at all)
    double centreX = -0.02;      ///< pattern centre relative to the right shoulder (x)
    double height = 0.05;        ///< pattern centre below the shoulders (y down)
    double rebound = 0.45;       ///< rebound height after each ictus, relative to the size
    double smoothness = 0.6;     ///< 0 sharp .. 1 smooth (shapes the speed profile between ictus points)
    double click = 0.12;         ///< how long the hand rests at the ictus in staccato (fraction of a beat)
    double lead = 0.06;          ///< seconds the gesture leads the sound
    double timingJitter = 0.012; ///< seconds of human timing noise per beat
    double leftActivity = 0.7;   ///< probability of using the left hand where the score asks for it
    double leftSmoothing = 0.25; ///< seconds of the left hand's lag between gestures
    bool restAtSide = false;     ///< idle left hand hangs at the side (else held in front)
    double nod = 0.006;          ///< head nod on strong beats
    double sway = 0.006;         ///< torso sway
    double upperArm = 0.14, forearm = 0.13, torso = 0.27, hipWidth = 0.126, neck = 0.072;
    double jitter = 0.001;       ///< pose-estimation noise (std per coordinate)
    double outlierRate = 0.003;  ///< outlier frames per frame
};

/** Draws a conductor at random. */
ConductorStyle drawConductorStyle (uint64_t seed);

/** The conductor's motion for the score at 30 fps (score.duration seconds), normalized as ConductorMotion100
    (mean shoulder width 0.2, mean hip centre (0.5, 0.75)), every value in [0, 1]. noisy = false leaves out the
    pose-estimation noise (jitter and outliers) so tests can see the clean gesture. */
Motion conductScore (const Score& score, const ConductorStyle& style, uint64_t seed, bool noisy = true);

} // namespace ictus::synth
