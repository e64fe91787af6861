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
        out.push_back ({ { "start", std::max (0.0, m.start) },
                         { "meter", std::to_string (m.numerator) + "/" + std::to_string (m.denominator) },
                         { "conductedBeatsPerBar", m.beatsPerBar } });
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

nlohmann::json roomJson (const Room& r)
{
    if (r.dry())
        return nullptr;
    return { { "rt60", r.rt60 },
             { "crossoverHz", roomCrossoverHz },
             { "preDelayMs", r.preDelayMs },
             { "drrDb", r.drrDb },
             { "reflections", r.reflections } };
}

nlohmann::json masteringJson (const Mastering& m)
{
    const Compressor& c = m.compressor;
    const Limiter& l = m.limiter;
    nlohmann::json out { { "compressor", nullptr }, { "limiter", nullptr }, { "loudnessLufs", nullptr } };
    if (c.active)
        out["compressor"] = { { "detector", c.rms ? "rms" : "peak" },
                              { "thresholdDb", c.thresholdDb },
                              { "ratio", c.ratio },
                              { "attackMs", c.attackMs },
                              { "releaseMs", c.releaseMs },
                              { "kneeDb", c.kneeDb },
                              { "makeupDb", c.makeupDb } };
    if (l.active)
    {
        out["limiter"] = { { "ceilingDb", l.ceilingDb },
                           { "lookaheadMs", l.lookaheadMs },
                           { "releaseMs", l.releaseMs } };
        if (! m.loudness)
            out["limiter"]["driveDb"] = l.driveDb;
    }
    if (m.loudness)
        out["loudnessLufs"] = m.loudnessLufs;
    return out;
}

nlohmann::json chainJson (const RenderChain& c)
{
    return { { "reverbRoom", c.reverbRoom },
             { "reverbDamp", c.reverbDamp },
             { "reverbWidth", c.reverbWidth },
             { "reverbLevel", c.reverbLevel },
             { "chorus", c.chorus },
             { "lowShelf", { c.lowShelfHz, c.lowShelfDb } },
             { "peak", { c.peakHz, c.peakQ, c.peakDb } },
             { "highShelf", { c.highShelfHz, c.highShelfDb } },
             { "lowpassHz", c.lowpassHz },
             { "highpassHz", c.highpassHz },
             { "noiseSnrDb", c.noiseSnrDb },
             { "humDb", c.humDb },
             { "peakDbfs", c.peakDbfs },
             { "drive", c.drive },
             { "fluidReverb", c.fluidReverb() },
             { "room", roomJson (c.room) },
             { "mastering", masteringJson (c.mastering) },
             { "level", c.mastering.loudness ? "loudness" : "peak" },
             { "ensembleSpreadMs", c.ensembleSpreadMs },
             { "noteJitterMs", c.noteJitterMs },
             { "codec", c.codec == LossyCodec::none
                            ? nlohmann::json (nullptr)
                            : nlohmann::json { { "name", codecName (c.codec) }, { "kbps", c.codecKbps } } } };
}

nlohmann::json styleJson (const ConductorStyle& s)
{
    return { { "size", s.size },
             { "dynamicRange", s.dynamicRange },
             { "height", s.height },
             { "rebound", s.rebound },
             { "smoothness", s.smoothness },
             { "click", s.click },
             { "leadSeconds", s.lead },
             { "leftActivity", s.leftActivity },
             { "nod", s.nod },
             { "sway", s.sway },
             { "width", s.width },
             { "bounce", s.bounce },
             { "lean", s.lean },
             { "weightShift", s.weightShift },
             { "shrug", s.shrug },
             { "roll", s.roll },
             { "headTurn", s.headTurn },
             { "facing", s.facing },
             { "jitter", s.jitter },
             { "outlierRate", s.outlierRate },
             { "camera",
               { { "scale", s.framing.scale },
                 { "roll", s.framing.roll },
                 { "shear", s.framing.shear },
                 { "offset", { s.framing.offsetX, s.framing.offsetY } },
                 { "aspect", s.framing.aspect } } } };
}

} // namespace

nlohmann::json truthJson (const Score& score, const RenderChain& chain, const ConductorStyle& style,
                          const std::string& soundFont)
{
    nlohmann::json instruments = nlohmann::json::array();
    const std::vector<double> offsets = ensembleOffsets (score, chain);
    for (std::size_t k = 0; k < score.instruments.size(); ++k)
    {
        const Instrument& i = score.instruments[k];
        instruments.push_back ({ { "part", i.name },
                                 { "program", i.program },
                                 { "volume", i.volume },
                                 { "pan", i.pan },
                                 { "timingOffsetMs", 1000.0 * offsets[k] } });
    }
    nlohmann::json render = chainJson (chain);
    if (! soundFont.empty())
        render["soundFont"] = soundFont;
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
             { "render", render },
             { "conductor", styleJson (style) } };
}

} // namespace ictus::synth
