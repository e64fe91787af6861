#pragma once

#include "synth/Conductor.h"
#include "synth/Render.h"
#include "synth/Score.h"

#include <nlohmann/json.hpp>

#include <string>

namespace ictus::synth
{

/** The ground truth of a clip as stored in truth.json: beats and downbeats in seconds (inside the clip), meter
    spans, tempo curve, dynamics curve, fermatas, pauses, and the drawn render chain (with the soundfont, when given,
    the room, the mastering and each instrument's timing offset) and conductor style. */
nlohmann::json truthJson (const Score& score, const RenderChain& chain, const ConductorStyle& style,
                          const std::string& soundFont = {});

/** The sounding beats inside [0, duration), in seconds (what truth.json calls "beats"). */
std::vector<double> trueBeats (const Score& score, bool downbeatsOnly = false);

} // namespace ictus::synth
