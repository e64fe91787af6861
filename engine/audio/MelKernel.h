#pragma once

// Internal to ictus_audio (not for other modules): the per-frame STFT + mel kernel shared by the whole-file and the
// streaming paths, so that both compute bit-identical frames.

#include <cstddef>
#include <vector>

struct AVTXContext;

namespace ictus::detail
{

/** One STFT frame through the Slaney filterbank: 2048 samples in, 128 ascending mel powers out. Not thread-safe
    (one per thread): it owns the FFT plan and scratch buffers. */
class MelKernel
{
public:
    MelKernel();
    ~MelKernel();
    MelKernel (const MelKernel&) = delete;
    MelKernel& operator= (const MelKernel&) = delete;

    /** Windows frame[0..2047] with the periodic Hann window, |rfft|^2, and the mel filterbank into mel[0..127]. */
    void process (const float* frame, float* mel);

private:
    AVTXContext* tx = nullptr;
    void (*txFn) (AVTXContext*, void*, void*, std::ptrdiff_t) = nullptr;
    float* input = nullptr;
    float* spectrum = nullptr; ///< 1025 complex values (interleaved re, im)
    std::vector<float> power;
};

/** The two OpenCV INTER_LINEAR taps for destination index dx: value = src[index] * (1 - frac) + src[index + 1] * frac
    (the second tap is unused when frac is 0). scale is source frames per destination frame. */
struct LinearTap
{
    int index = 0;
    float frac = 0.0f;
};

/** The tap of dx, clamped to srcFrames as cv::resize clamps. */
LinearTap linearTap (int dx, double scale, int srcFrames);

/** The unclamped source frame a tap needs last (index + 1), for the streaming path's readiness test. */
int lastSourceFrameNeeded (int dx, double scale);

} // namespace ictus::detail
