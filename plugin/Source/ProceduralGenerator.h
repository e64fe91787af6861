#pragma once

#include "MotionGenerator.h"

namespace ictus
{

/** A model-free stand-in: a rest pose whose wrists beat in a simple pattern scaled by the audio's loudness.
    Used when no model is loaded (the status line says so) and by the tests as a fast, deterministic generator. */
class ProceduralGenerator : public MotionGenerator
{
public:
    /** The generator's identity ("procedural", no file). */
    ModelInfo info() const override;

    /** Appends frames computed from each frame's RMS; checks cancel every frame. */
    Motion extend (const Motion& sofar, const AudioSpan& audio, int targetFrames, const GenerationSettings& settings,
                   const std::function<void (float)>& progress, const std::atomic<bool>& cancel) override;

    /** The rest pose (13 joints, ConductorMotion100 coordinates). */
    static const float* restPose();
};

} // namespace ictus
