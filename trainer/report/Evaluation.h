#pragma once

// `ictus evaluate`: motion for every clip of a split from each system (the model, baselines, reference rows), then
// the §7 metrics under the paper or the corrected protocol.

#include "ictus/Types.h"
#include "ictus/Presentation.h"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace ictus::cli
{

/** What to evaluate and how. */
struct EvaluationSettings
{
    std::string data, split = "test", model, features, protocol = "corrected";
    std::vector<std::string> baselines;
    int steps = 0, clips = 0, threads = 0; ///< steps 0: each model's default (50, a distilled model its own)
    int fgdFloorDraws =
        0; ///< corrected protocol: random draws of other ground-truth clips whose FGD is reported (0 = none)
    float guidance = -1.0f; ///< < 0: each model's default, as generate gives it (suggestedGuidance for a model trained
                            ///< for guidance, else 1; 1 under the paper protocol)
    std::pair<float, float> guidanceInterval { 0.0f, 1.0f }; ///< t / 1000 range of the guided steps (Request)
    std::vector<int> alwaysGuided; ///< keypoints guided at every step, outside the interval too (Request)
    uint64_t seed = 0;
    int overlap = 0;               ///< motion frames each long-form window shares with the one before (Request)
    bool trueBeats = true;         ///< corrected protocol: use a clip's truth.json beats when present (synthetic data)
    bool bfloat16 = true;          ///< generation's bfloat16 stylization where the CPU has it (Request::bfloat16)
    bool conditionOnTruth = false; ///< beat-phase models follow truth.json's beats (a perfect beat source's bound)
    bool presented = false;        ///< also score each generated system as `presentation` shows it
    bool skipBadClips = false;     ///< evaluate the split's valid clips, naming the others (default: refuse the split)
    Presentation presentation;     ///< generate's default: smoothed, limbs held
};

/** One system's motion for every clip, and its metric values. */
struct SystemResult
{
    std::string name;
    std::vector<Motion> motions;
    nlohmann::json metrics = nlohmann::json::object();
    std::string file, sha256; ///< a generated system's model file and the SHA-256 of its bytes
};

/** Everything an evaluation produced (for the table, the JSON and the HTML report). */
struct Evaluation
{
    EvaluationSettings settings;
    std::vector<std::string> clipNames;
    std::vector<std::string> skippedClips; ///< with skipBadClips: the split's folders not evaluated, and why
    std::vector<MelFrames> mels;
    std::vector<BeatGrid> truthBeats; ///< per clip, truth.json's beats and bars (none where it has none)
    std::vector<std::vector<double>> musicBeatSeconds; ///< per clip, the beats the corrected BC used
    std::vector<SystemResult> systems;                 ///< ground truth first
    nlohmann::json fgdFloor;                           ///< fgdFloor's summary, null when not asked for or not possible
};

/** Runs the evaluation. Throws ictus::Error on bad input (data, checkpoints of the wrong kind). */
Evaluation evaluate (const EvaluationSettings& settings);

/** The metric table as text, one row per system. */
std::string metricTable (const Evaluation& evaluation);

/** The evaluation as JSON (settings, per-system metrics). */
nlohmann::json evaluationJson (const Evaluation& evaluation);

} // namespace ictus::cli
