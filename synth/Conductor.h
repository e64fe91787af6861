#pragma once

#include "synth/Score.h"

#include "ictus/Types.h"

#include <cstdint>

namespace ictus::synth
{

/** How the camera framed one clip: applied to the normalized pose about the hip centre (0.5, 0.75). */
struct Framing
{
    double scale = 1.0; ///< zoom (1 = shoulder width 0.2 on average)
    double roll = 0.0;  ///< radians, the camera's tilt about its axis
    double shear = 0.0; ///< x shift per unit of height above the hips (a camera off to one side, a lean in the picture)
    double offsetX = 0.0, offsetY = 0.0; ///< where the conductor stands in the picture
    double aspect = 1.0; ///< heights against widths: a camera above or below the conductor foreshortens the body
};

/** One conductor's personal style and body, drawn at random per clip. */
struct ConductorStyle
{
    double size = 0.2;           ///< beat-pattern size at ff (normalized units)
    double width = 1.3;          ///< lateral spread of the pattern relative to its size
    double dynamicRange = 0.6;   ///< how much the pattern shrinks towards pp (0 = not at all)
    double centreX = -0.02;      ///< pattern centre relative to the right shoulder (x)
    double height = 0.05;        ///< pattern centre below the shoulders (y down)
    double rebound = 1.1;        ///< rebound height after each ictus, relative to the size
    double smoothness = 0.6;     ///< 0 sharp .. 1 smooth (shapes the speed profile between ictus points)
    double click = 0.12;         ///< how long the hand rests at the ictus in staccato (fraction of a beat)
    double lead = 0.06;          ///< seconds the gesture leads the sound
    double timingJitter = 0.012; ///< seconds of human timing noise per beat
    double leftActivity = 0.7;   ///< probability of using the left hand where the score asks for it
    double leftSmoothing = 0.25; ///< seconds of the left hand's lag between gestures
    bool restAtSide = false;     ///< idle left hand hangs at the side (else held in front)
    double nod = 0.012;          ///< head nod on strong beats (y)
    double sway = 0.02;          ///< torso sway (x at the shoulders, slow)
    double bounce = 0.006;       ///< the whole body's dip into each ictus (knees), scaled by the dynamics
    double lean = 0.015;         ///< the head and shoulders leaning in with the dynamics and phrases (y at the head)
    double weightShift = 0.02;   ///< slow lateral shift of the hips from foot to foot
    double roll =
        0.08; ///< how far the upper body rolls towards the beat hand as it rises (radians per unit of elevation)
    double shrug = 0.06;    ///< how much a shoulder rises as its hand rises (fraction of the hand's rise)
    double headTurn = 0.25; ///< radians of the head turning to look at the orchestra and follow the cues
    double facing = 0.0;    ///< radians the head is turned from the camera on average (where the orchestra sits)
    double upperArm = 0.15, forearm = 0.11, torso = 0.26, hipWidth = 0.126, neck = 0.072;
    double jitter = 0.001;      ///< pose-estimation noise (std per coordinate)
    double outlierRate = 0.003; ///< outlier frames per frame
    Framing framing;            ///< the camera's view of this clip
};

/** Draws a conductor at random. */
ConductorStyle drawConductorStyle (uint64_t seed);

/** The conductor's motion for the score at 30 fps (score.duration seconds): normalized as ConductorMotion100
    (mean shoulder width 0.2, mean hip centre (0.5, 0.75)), then seen through the style's camera framing, every value
    in [0, 1]. noisy = false leaves out the pose-estimation noise (jitter and outliers) so tests can see the clean
   gesture. */
Motion conductScore (const Score& score, const ConductorStyle& style, uint64_t seed, bool noisy = true);

} // namespace ictus::synth
