#include "diffusion/LongForm.h"

#include "diffusion/Framing.h"

#include "core/Threads.h"
#include "ictus/Error.h"

#include <algorithm>

namespace ictus
{

void LongFormOptions::validate (int positionTable) const
{
    check (window >= 2 && window <= positionTable, "long-form: window of " + std::to_string (window)
                                                       + " frames must be in 2.." + std::to_string (positionTable));
    check (overlap >= 0 && overlapFrames() < window, "long-form: overlap " + std::to_string (overlapFrames())
                                                         + " must be smaller than the window "
                                                         + std::to_string (window));
    check (melMargin >= 0, "long-form: negative mel margin");
    check (extensionContext >= 0 && extensionContextFrames() < window,
           "long-form: an extension's context of " + std::to_string (extensionContextFrames())
               + " frames must be smaller than the window " + std::to_string (window));
    check (frames >= 0, "long-form: negative frame count " + std::to_string (frames));
}

namespace
{
/** An extension (done > 0): whole windows, each after the first starting `overlap` before the motion so far ends and
    the last moved back to end the piece (more known frames). Measured with the long-form tests' model, extensions in
    equal shorter windows joined 3 times worse (largest join 1.05 x the largest step inside windows, against 0.33).
    An extension of fewer new frames than the overlap (a live stream's) with a `context`: one window of the last
    `context` frames and the new ones (LongFormOptions::extensionContext has the measurement). */
std::vector<WindowPlan> planExtension (int done, int total, int window, int overlap, int context)
{
    if (context > 0 && done < total && total - done < overlap)
        return { { std::max (0, done - context), total, std::min (done, context) } };
    std::vector<WindowPlan> plan;
    while (done < total)
    {
        const int start = std::max (0, std::min (done - overlap, total - window));
        const int end = std::min (start + window, total);
        plan.push_back ({ start, end, done - start });
        done = end;
    }
    return plan;
}
} // namespace

std::vector<WindowPlan> planWindows (int done, int total, int window, int overlap, int context)
{
    if (done > 0)
        return planExtension (done, total, window, overlap, context);
    // A whole piece: the fewest windows of at most `window` frames that cover it with `overlap` frames between
    // neighbours, all of one length. Every join has `overlap` known frames, as all but the last of whole windows
    // would, with less to denoise (60 s in 900-frame windows: 3 x 750 frames, not 3 x 900).
    std::vector<WindowPlan> plan;
    const int count = total <= window ? 1 : (total - overlap + window - overlap - 1) / (window - overlap);
    const int length = (total + (count - 1) * overlap + count - 1) / count;
    for (int i = 0, start = 0, covered = 0; i < count; ++i)
    {
        const int end = i + 1 == count ? total : start + length;
        plan.push_back ({ start, end, covered - start });
        covered = end;
        start = end - overlap;
    }
    return plan;
}

namespace
{
uint64_t windowSeed (uint64_t seed, int start)
{
    uint64_t z = seed + 0x9E3779B97F4A7C15ull * (uint64_t (start) + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/** Motion frames of music encoded in one pass at most (60 s: 0.46 MB of features), so that memory stays bounded by
    a group of windows however long the piece. */
constexpr int encodedSpan = 1800;

/** The music features of motion frames [first, first + frames) for windows [begin, end) of a plan, in one pass of
    the featurizer over their mel with `margin` motion frames of context on each side (the encoder sees +-18 mel
    frames, so each frame's features are those a pass over its own window with the margin gives, without encoding
    the overlaps twice). */
struct GroupFeatures
{
    torch::Tensor features; ///< (1, frames, F)
    int first = 0;
    std::size_t end = 0; ///< the first window after the group
};

/** The features of the windows from `begin` on that lie within encodedSpan frames of its start (at least one). */
GroupFeatures groupFeatures (const MusicFeaturizer& music, const torch::Tensor& mel,
                             const std::vector<WindowPlan>& plan, std::size_t begin, int margin)
{
    GroupFeatures g;
    g.end = begin + 1;
    while (g.end < plan.size() && plan[g.end].end - plan[begin].start <= encodedSpan)
        ++g.end;
    const int last = plan[g.end - 1].end;
    g.first = std::max (0, plan[begin].start - margin);
    const int64_t melFrom = 3 * int64_t (g.first),
                  melTo = std::min<int64_t> (mel.size (0), 3 * int64_t (last + margin));
    g.features = music (mel.narrow (0, melFrom, melTo - melFrom).unsqueeze (0));
    check (g.features.dim() == 3 && g.features.size (1) >= last - g.first,
           "long-form: the music featurizer returned " + c10::str (g.features.sizes()) + " for "
               + std::to_string (melTo - melFrom) + " mel frames");
    return g;
}

/** A window's condition: its frames of the plan's music features, then the piece's own features of those frames
    when there are any. */
torch::Tensor windowFeatures (const GroupFeatures& music, const WindowPlan& w, const torch::Tensor& piece)
{
    auto f = music.features.narrow (1, w.start - music.first, w.end - w.start);
    if (! piece.defined())
        return f;
    return torch::cat ({ f, piece.narrow (0, w.start, w.end - w.start).unsqueeze (0).to (f.dtype()) }, 2);
}
} // namespace

torch::Tensor generateLongForm (Denoiser& den, const GaussianDiffusion& diffusion,
                                const MusicFeaturizer& musicFeaturizer, const torch::Tensor& mel,
                                const torch::Tensor& sofar, const LongFormOptions& o, const LongFormControl& control,
                                const torch::Tensor& pieceFeatures)
{
    o.validate (den->config.numFrames);
    o.sample.validate (diffusion.steps());
    check (mel.dim() == 2 && mel.size (1) == 128,
           "long-form: mel must be (frames, 128), got " + c10::str (mel.sizes()));
    const int covered = static_cast<int> ((mel.size (0) + 2) / 3);
    const int done = sofar.defined() ? static_cast<int> (sofar.size (0)) : 0;
    const int total = o.frames > 0 ? std::max (done, std::min (o.frames, covered)) : covered;
    check (done <= covered, "long-form: " + std::to_string (done) + " frames of motion so far, but the mel covers only "
                                + std::to_string (covered));
    check (! pieceFeatures.defined() || (pieceFeatures.dim() == 2 && pieceFeatures.size (0) >= total),
           "long-form: piece features " + (pieceFeatures.defined() ? c10::str (pieceFeatures.sizes()) : std::string())
               + " must have a row per motion frame (" + std::to_string (total) + ")");
    torch::NoGradGuard noGrad;
    auto out = torch::zeros ({ total, den->config.inputFeats });
    if (done > 0)
        out.narrow (0, 0, done).copy_ (sofar);
    const auto plan = planWindows (done, total, o.window, o.overlapFrames(), o.extensionContextFrames());
    auto uncond = o.sample.guidance != 1.0 ? den->unconditional (1) : MusicCondition();
    int finished = done;
    const auto sampleWindow = [&] (std::size_t w, const GroupFeatures& music)
    {
        const auto& p = plan[w];
        auto cond = den->encode (windowFeatures (music, p, pieceFeatures));
        auto gen = seededGenerator (windowSeed (o.seed, p.start));
        auto xT = torch::randn ({ 1, p.end - p.start, den->config.inputFeats }, gen);
        auto known = p.known > 0 ? out.narrow (0, p.start, p.known).unsqueeze (0) : torch::Tensor();
        auto onStep = [&] (int i, int n)
        {
            if (control.progress)
                control.progress ((double (w) + double (i) / n) / double (plan.size()));
            return ! (control.cancel && control.cancel->load());
        };
        auto sample = o.sample;
        if (o.holdFraming && p.start + p.known > 0)
            sample.framingSize = torsoSize (out.narrow (0, 0, p.start + p.known).unsqueeze (0), sample.imageOffset);
        auto x = ddimSample (den, diffusion, cond, o.sample.guidance != 1.0 ? &uncond : nullptr, xT, sample, gen, known,
                             onStep);
        if (! x.defined())
            return false;
        out.narrow (0, p.start + p.known, p.end - p.start - p.known)
            .copy_ (x[0].narrow (0, p.known, p.end - p.start - p.known));
        finished = p.end;
        return true;
    };
    bool cancelled = false;
    for (std::size_t begin = 0; begin < plan.size() && ! cancelled;)
    {
        const auto music = groupFeatures (musicFeaturizer, mel, plan, begin, o.melMargin); // libtorch's pool for it
        ScopedBlasThreading blasFirst; // then one thread for the windows (each window's condition too: its small
                                       // products at 2 threads after the convolutions took 0.44 s of 0.83)
        for (; begin < music.end && ! cancelled; ++begin)
            cancelled = ! sampleWindow (begin, music);
    }
    if (control.progress && finished == total)
        control.progress (1.0);
    return out.narrow (0, 0, finished).clone();
}

} // namespace ictus
