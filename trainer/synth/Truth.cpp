// truth.json: the score's ground truth beside each generated folder.
#include "synth/Truth.h"

namespace ictus::synth
{

std::vector<double> trueBeats (const Score& score, bool downbeatsOnly)
{
    std::vector<double> times;
    for (const Beat& b : score.beats)
        if (b.sounding && b.time >= 0 && b.time < score.duration && (! downbeatsOnly || b.index == 0))
            times.push_back (b.time);
    return times;
}

namespace
{

nlohmann::json curve (const std::vector<CurvePoint>& points, double duration, const char* name, bool marking)
{
    nlohmann::json out = nlohmann::json::array();
    for (const CurvePoint& p : points)
        if (p.time >= 0 && p.time < duration)
        {
            nlohmann::json e { { "time", p.time }, { name, p.value } };
            if (marking)
                e["marking"] = dynamicMarking (p.value);
            out.push_back (e);
        }
    return out;
}

nlohmann::json meters (const Score& score)
{
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t i = 0; i < score.meters.size(); ++i)
    {
        const MeterSpan& m = score.meters[i];
        const bool next = i + 1 < score.meters.size();
        if (next && score.meters[i + 1].start <= 0)
            continue;
        int conducted = m.numerator;
        for (const Beat& b : score.beats)
            if (b.time >= m.start && b.sounding)
            {
                conducted = b.beatsPerBar;
                break;
            }
        out.push_back ({ { "start", std::max (0.0, m.start) }, { "meter", std::to_string (m.numerator) + "/" + std::to_string (m.denominator) },
                         { "conductedBeatsPerBar", conducted } });
    }
    return out;
}

nlohmann::json spans (const std::vector<Span>& list, double duration)
{
    nlohmann::json out = nlohmann::json::array();
    for (const Span& s : list)
        if (s.end > 0 && s.start < duration)
            out.push_back ({ std::max (0.0, s.start), std::min (duration, s.end) });
    return out;
}

nlohmann::json chainJson (const RenderChain& c)
{
    return { { "reverbRoom", c.reverbRoom }, { "reverbDamp", c.reverbDamp }, { "reverbWidth", c.reverbWidth },
             { "reverbLevel", c.reverbLevel }, { "chorus", c.chorus }, { "lowShelf", { c.lowShelfHz, c.lowShelfDb } },
             { "peak", { c.peakHz, c.peakQ, c.peakDb } }, { "highShelf", { c.highShelfHz, c.highShelfDb } },
             { "lowpassHz", c.lowpassHz }, { "highpassHz", c.highpassHz }, { "noiseSnrDb", c.noiseSnrDb },
             { "humDb", c.humDb }, { "peakDbfs", c.peakDbfs }, { "drive", c.drive } };
}

nlohmann::json styleJson (const ConductorStyle& s)
{
    return { { "size", s.size }, { "dynamicRange", s.dynamicRange }, { "height", s.height }, { "rebound", s.rebound },
             { "smoothness", s.smoothness }, { "click", s.click }, { "leadSeconds", s.lead },
             { "leftActivity", s.leftActivity }, { "nod", s.nod }, { "sway", s.sway }, { "width", s.width },
             { "bounce", s.bounce }, { "lean", s.lean }, { "weightShift", s.weightShift }, { "shrug", s.shrug }, { "roll", s.roll },
             { "headTurn", s.headTurn }, { "facing", s.facing }, { "jitter", s.jitter },
             { "outlierRate", s.outlierRate },
             { "camera", { { "scale", s.framing.scale }, { "roll", s.framing.roll }, { "shear", s.framing.shear },
                           { "offset", { s.framing.offsetX, s.framing.offsetY } }, { "aspect", s.framing.aspect } } } };
}

} // namespace

nlohmann::json truthJson (const Score& score, const RenderChain& chain, const ConductorStyle& style)
{
    nlohmann::json instruments = nlohmann::json::array();
    for (const Instrument& i : score.instruments)
        instruments.push_back ({ { "part", i.name }, { "program", i.program }, { "volume", i.volume }, { "pan", i.pan } });
    std::vector<double> fermatas;
    for (double t : score.fermatas)
        if (t >= 0 && t < score.duration)
            fermatas.push_back (t);
    return { { "duration", score.duration },
             { "key", score.key },
             { "beats", trueBeats (score) },
             { "downbeats", trueBeats (score, true) },
             { "meter", meters (score) },
             { "tempo", curve (score.tempo, score.duration, "bpm", false) },
             { "dynamics", curve (score.dynamics, score.duration, "level", true) },
             { "fermatas", fermatas },
             { "pauses", spans (score.pauses, score.duration) },
             { "instruments", instruments },
             { "render", chainJson (chain) },
             { "conductor", styleJson (style) } };
}

} // namespace ictus::synth
