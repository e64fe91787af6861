#pragma once

#include <cstdint>
#include <vector>

namespace ictus
{

/** Rates and sizes fixed by ConductorMotion100 (spec §1, §2). */
namespace layout
{
constexpr int joints = 13;    ///< the first 13 COCO keypoints
constexpr int coords = 2;     ///< x, y (image convention: y down)
constexpr int motionFps = 30; ///< motion frames per second
constexpr int melFps = 90;    ///< mel frames per second (3 per motion frame)
constexpr int melBins = 128;  ///< mel bands (row 0 = highest band after the flip)
constexpr int melPerMotion = melFps / motionFps;
constexpr int sampleRate = 22050; ///< the rate audio is resampled to before the mel
} // namespace layout

/** ConductorMotion100's mean pose, (x, y) per keypoint 0..12 in its coordinates: the dataset's per-keypoint means
    (Chen et al. 2021, as the VirtualConductor authors' M2S-Net stores them in its input normalisation). */
constexpr float datasetMeanPose[layout::joints * layout::coords] = {
    0.506f, 0.409f, 0.527f, 0.387f, 0.487f, 0.385f, 0.554f, 0.383f, 0.452f, 0.378f, 0.601f, 0.479f, 0.399f,
    0.483f, 0.652f, 0.596f, 0.344f, 0.612f, 0.625f, 0.603f, 0.344f, 0.632f, 0.563f, 0.751f, 0.437f, 0.750f
};

/** A mel spectrogram as ConductorMotion100 stores it: frames x 128 values in [0, 1] at 90 Hz, row-major. */
struct MelFrames
{
    int frames = 0;
    std::vector<float> values; ///< frames * layout::melBins

    /** The value of one bin of one frame. */
    float at (int frame, int bin) const { return values[std::size_t (frame) * layout::melBins + std::size_t (bin)]; }
};

/** Conductor motion as ConductorMotion100 stores it: frames x 13 joints x (x, y) at 30 fps, row-major. */
struct Motion
{
    int frames = 0;
    std::vector<float> xy; ///< frames * layout::joints * layout::coords

    /** The x coordinate of a joint in a frame. */
    float x (int frame, int joint) const
    {
        return xy[(std::size_t (frame) * layout::joints + std::size_t (joint)) * 2];
    }

    /** The y coordinate of a joint in a frame. */
    float y (int frame, int joint) const
    {
        return xy[(std::size_t (frame) * layout::joints + std::size_t (joint)) * 2 + 1];
    }

    /** The duration in seconds. */
    double seconds() const { return frames / double (layout::motionFps); }
};

/** Where the beats and bars of a piece are: beat times and, when known, each beat's place in its bar. */
struct BeatGrid
{
    std::vector<double> seconds;  ///< ascending beat times from the piece's start
    std::vector<int> indexInBar;  ///< per beat, 0 on a downbeat; empty when the bars are unknown
    std::vector<int> beatsPerBar; ///< per beat, the conducted beats of its bar; empty when unknown

    /** Whether every beat has its place in the bar. */
    bool hasBars() const
    {
        return ! seconds.empty() && indexInBar.size() == seconds.size() && beatsPerBar.size() == seconds.size();
    }
};

} // namespace ictus
