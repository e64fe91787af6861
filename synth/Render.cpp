// Offline FluidSynth rendering of a Score (fluid_synth_write_float, no audio driver), as an ensemble plays it.
#include "synth/Random.h"
#include "synth/Render.h"

#include "ictus/Error.h"

#include <fluidsynth.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>

namespace ictus::synth
{

std::vector<float> StereoAudio::mono() const
{
    std::vector<float> m (left.size());
    for (std::size_t i = 0; i < m.size(); ++i)
        m[i] = 0.5f * (left[i] + right[i]);
    return m;
}

std::vector<double> ensembleOffsets (const Score& score, const RenderChain& chain)
{
    std::vector<double> offsets (score.instruments.size(), 0.0);
    if (chain.ensembleSpreadMs <= 0 || offsets.size() < 2)
        return offsets;
    Random rng (chain.timingSeed);
    double mean = 0, square = 0;
    for (double& o : offsets)
        mean += (o = rng.normal()) / double (offsets.size());
    for (double& o : offsets)
    {
        o -= mean;
        square += o * o / double (offsets.size());
    }
    const double scale = square > 0 ? chain.ensembleSpreadMs / 1000.0 / std::sqrt (square) : 0.0;
    for (double& o : offsets)
        o *= scale;
    return offsets;
}

namespace
{

/** The ensemble offsets by MIDI channel. */
std::array<double, 16> channelOffsets (const Score& score, const RenderChain& chain)
{
    const std::vector<double> offsets = ensembleOffsets (score, chain);
    std::array<double, 16> byChannel {};
    for (std::size_t i = 0; i < offsets.size(); ++i)
        byChannel[std::size_t (score.instruments[i].channel & 15)] = offsets[i];
    return byChannel;
}

} // namespace

std::vector<Note> performedNotes (const Score& score, const RenderChain& chain)
{
    std::vector<Note> notes = score.notes;
    if (chain.ensembleSpreadMs <= 0 && chain.noteJitterMs <= 0)
        return notes;
    const std::array<double, 16> byChannel = channelOffsets (score, chain);
    Random rng (mixSeed (chain.timingSeed + 1));
    const double jitter = chain.noteJitterMs / 1000.0;
    for (Note& n : notes)
    {
        const double shift = byChannel[std::size_t (n.channel & 15)];
        const double start = n.start + shift + jitter * rng.normal();
        const double end = n.end + shift + jitter * rng.normal();
        n.start = start;
        n.end = std::max (end, start + 0.03);
    }
    return notes;
}

namespace
{

struct Event
{
    double time;
    int order; ///< note-offs before controls before note-ons at the same time
    int channel, a, b;
};

struct SettingsDeleter
{
    void operator() (fluid_settings_t* s) const { delete_fluid_settings (s); }
};
struct SynthDeleter
{
    void operator() (fluid_synth_t* s) const { delete_fluid_synth (s); }
};
using SettingsPtr = std::unique_ptr<fluid_settings_t, SettingsDeleter>;
using SynthPtr = std::unique_ptr<fluid_synth_t, SynthDeleter>;

/** Keeps one synth with the soundfont loaded for the process, so FluidSynth's sample cache makes later loads cheap. */
void keepSoundFontLoaded (const std::string& path)
{
    static std::mutex mutex;
    static std::vector<std::pair<std::string, std::pair<SettingsPtr, SynthPtr>>> keepers;
    std::lock_guard<std::mutex> lock (mutex);
    for (auto& k : keepers)
        if (k.first == path)
            return;
    fluid_set_log_function (FLUID_WARN, nullptr, nullptr);
    fluid_set_log_function (FLUID_INFO, nullptr, nullptr);
    fluid_set_log_function (FLUID_DBG, nullptr, nullptr);
    SettingsPtr settings (new_fluid_settings());
    SynthPtr synth (new_fluid_synth (settings.get()));
    if (fluid_synth_sfload (synth.get(), path.c_str(), 1) == FLUID_FAILED)
        throw Error (path, "cannot load the soundfont (install fluid-soundfont-gm or pass another .sf2)");
    keepers.emplace_back (path, std::make_pair (std::move (settings), std::move (synth)));
}

SettingsPtr makeSettings (const RenderChain& chain, int sampleRate)
{
    SettingsPtr s (new_fluid_settings());
    fluid_settings_setnum (s.get(), "synth.sample-rate", sampleRate);
    fluid_settings_setint (s.get(), "synth.polyphony", 384);
    fluid_settings_setint (s.get(), "synth.cpu-cores", 1);
    fluid_settings_setint (s.get(), "synth.threadsafe-api", 0);
    fluid_settings_setnum (s.get(), "synth.gain", 0.25);
    fluid_settings_setint (s.get(), "synth.reverb.active", chain.fluidReverb() ? 1 : 0);
    fluid_settings_setnum (s.get(), "synth.reverb.room-size", chain.reverbRoom);
    fluid_settings_setnum (s.get(), "synth.reverb.damp", chain.reverbDamp);
    fluid_settings_setnum (s.get(), "synth.reverb.width", chain.reverbWidth * 100.0);
    fluid_settings_setnum (s.get(), "synth.reverb.level", chain.reverbLevel);
    fluid_settings_setint (s.get(), "synth.chorus.active", chain.chorus ? 1 : 0);
    return s;
}

/** The performed notes' and the controls' events in time order; each control moves with its channel's offset. */
std::vector<Event> scheduleEvents (const Score& score, const RenderChain& chain)
{
    std::vector<Event> events;
    for (const Note& n : performedNotes (score, chain))
    {
        events.push_back ({ n.start, 2, n.channel, n.key, n.velocity });
        events.push_back ({ n.end, 0, n.channel, n.key, 0 });
    }
    const std::array<double, 16> byChannel = channelOffsets (score, chain);
    for (const Control& c : score.controls)
        events.push_back ({ c.time + byChannel[std::size_t (c.channel & 15)], 1, c.channel, c.controller, c.value });
    std::stable_sort (events.begin(), events.end(),
                      [] (const Event& x, const Event& y)
                      { return x.time != y.time ? x.time < y.time : x.order < y.order; });
    return events;
}

void applyEvent (fluid_synth_t* synth, const Event& e)
{
    if (e.order == 2)
        fluid_synth_noteon (synth, e.channel, e.a, e.b);
    else if (e.order == 0)
        fluid_synth_noteoff (synth, e.channel, e.a);
    else
        fluid_synth_cc (synth, e.channel, e.a, e.b);
}

void setUpInstruments (fluid_synth_t* synth, const Score& score)
{
    for (const Instrument& i : score.instruments)
    {
        fluid_synth_program_change (synth, i.channel, i.program);
        fluid_synth_cc (synth, i.channel, 7, i.volume);
        fluid_synth_cc (synth, i.channel, 10, i.pan);
        fluid_synth_cc (synth, i.channel, 91, i.reverbSend);
        fluid_synth_cc (synth, i.channel, 93, i.chorusSend);
    }
}

} // namespace

StereoAudio renderScore (const Score& score, const RenderChain& chain, int sampleRate, const std::string& soundFont)
{
    keepSoundFontLoaded (soundFont);
    SettingsPtr settings = makeSettings (chain, sampleRate);
    SynthPtr synth (new_fluid_synth (settings.get()));
    check (synth != nullptr, "FluidSynth: cannot create a synthesizer");
    if (fluid_synth_sfload (synth.get(), soundFont.c_str(), 1) == FLUID_FAILED)
        throw Error (soundFont, "cannot load the soundfont");
    setUpInstruments (synth.get(), score);

    const auto skip = std::size_t (std::lround (-score.renderStart * sampleRate));
    const auto total = skip + std::size_t (std::lround (score.duration * sampleRate));
    std::vector<float> left (total), right (total);
    std::size_t pos = 0;
    auto renderTo = [&] (std::size_t end)
    {
        for (end = std::min (end, total); pos < end;)
        {
            const int n = int (std::min<std::size_t> (end - pos, 4096));
            fluid_synth_write_float (synth.get(), n, left.data(), int (pos), 1, right.data(), int (pos), 1);
            pos += std::size_t (n);
        }
    };
    for (const Event& e : scheduleEvents (score, chain))
    {
        renderTo (std::size_t (std::max (0.0, std::round ((e.time - score.renderStart) * sampleRate))));
        applyEvent (synth.get(), e);
    }
    renderTo (total);
    applyRoom (left, right, chain.room, sampleRate);

    StereoAudio audio;
    audio.sampleRate = sampleRate;
    audio.left.assign (left.begin() + long (skip), left.end());
    audio.right.assign (right.begin() + long (skip), right.end());
    applyRenderChain (audio, chain);
    return audio;
}

} // namespace ictus::synth
