#pragma once

// Motion of any length: overlapping windows no longer than the trained window, each window's overlap inpainted
// to the previous window's result at every denoising step (as EDGE does), generated one after another; the music of
// the windows in each minute is encoded in one pass, so memory is bounded by a minute of music features and a window.
// The same machinery continues a piece as more mel frames arrive.

#include "diffusion/Sampler.h"

#include <atomic>
#include <functional>

namespace ictus
{

/** Music features of a mel slice: (1, Tm, 128) -> (1, ceil(Tm / 3), 64). The music encoder in production. */
using MusicFeaturizer = std::function<torch::Tensor (const torch::Tensor&)>;

/** Windowing and sampling of a long piece. */
struct LongFormOptions
{
    SampleOptions sample;
    int window = 900;   ///< motion frames per window (<= the position table and the trained length)
    int overlap = 0;    ///< frames shared with the previous window; 0 = window / 4
    int melMargin = 16; ///< extra motion frames of mel context on each side of a window for the encoder
    int frames = 0;     ///< motion frames to reach (0 = all the mel covers); the mel beyond is context only
    uint64_t seed = 0;  ///< each window's noise comes from (seed, window start): reproducible per window
    bool holdFraming =
        false; ///< each window after the first at the torso width and height of all motion before it (Framing.h)
    /** An extension of fewer new frames than the overlap (a live stream's few frames at a time) is drawn in one window
        of this many frames of the motion so far and the new ones; 0 = half the window. After a whole window (170-odd
        known frames, until session 31) a stream's arms moved far less than one shot's; after half a window,
        bench_lookahead (31 real recordings, 30 s, a seed each): the left hand's vertical spread 0.055 against 0.041
        (one shot 0.095), BC 0.410 / 0.575 against 0.398 / 0.561, 0.091 s per extension against 0.124; on synthetic
        clips' true beats 0.013-0.018 lower (resources/models/README.md, "Issue 29, session 31"). */
    int extensionContext = 0;

    /** Throws ictus::Error when the windowing is impossible. */
    void validate (int positionTable) const;

    /** The overlap in use. */
    int overlapFrames() const { return overlap > 0 ? overlap : window / 4; }

    /** The context of a short extension in use. */
    int extensionContextFrames() const { return extensionContext > 0 ? extensionContext : window / 2; }
};

/** One window of the plan: motion frames [start, end), of which [start, start + known) already exist. */
struct WindowPlan
{
    int start = 0, end = 0, known = 0;
};

/** The windows that take a piece from `done` existing frames to `total` frames, each sharing at least `overlap` frames
    with the motion before it: a whole piece in the fewest windows of equal length, an extension in whole windows, or,
    with a `context` and fewer new frames than the overlap, in one window of the last `context` frames and the new. */
std::vector<WindowPlan> planWindows (int done, int total, int window, int overlap, int context = 0);

/** Progress (0..1) and cancellation for a long generation. */
struct LongFormControl
{
    std::function<void (double)> progress;
    const std::atomic<bool>* cancel = nullptr;
};

/**
    Extends `sofar` (K, 26), possibly empty or undefined, to ceil(Tm / 3) frames for the whole mel (Tm, 128) of
    the piece, or to options.frames when that is fewer. Returns (N, 26) whose first K rows equal `sofar`; when
    cancelled, the frames of finished windows. `pieceFeatures` (at least N rows of F), when defined, is appended to
    every window's music features (DiffusionModel::pieceFeatures).
*/
torch::Tensor generateLongForm (Denoiser& denoiser, const GaussianDiffusion& diffusion, const MusicFeaturizer& music,
                                const torch::Tensor& mel, const torch::Tensor& sofar, const LongFormOptions& options,
                                const LongFormControl& control = {}, const torch::Tensor& pieceFeatures = {});

} // namespace ictus
