// The timeline of a composed clip: phrases, meters, tempo, dynamics, fermatas, pauses and the conducted beats.
#include "synth/Composer.h"

#include <algorithm>
#include <cmath>

namespace ictus::synth
{
using namespace detail;

const char* dynamicMarking (double level)
{
    static const char* marks[] = { "pp", "p", "mp", "mf", "f", "ff" };
    return marks[std::clamp (int (level * 6.0), 0, 5)];
}

namespace
{

struct MeterChoice
{
    int numerator, denominator, beatsPerBar, subdivision;
};

MeterChoice drawMeter (Random& rng, double bpm)
{
    switch (rng.weighted ({ 2.0, 3.0, 4.0, 1.5 }))
    {
        case 0:
            return { 2, 4, 2, 1 };
        case 1:
            return { 3, 4, 3, 1 };
        case 2:
            return { 4, 4, 4, 1 };
        default:
            return bpm < 100 ? MeterChoice { 6, 8, 2, 3 } : MeterChoice { 6, 8, 6, 1 };
    }
}

Texture drawTexture (Random& rng)
{
    return Texture (rng.weighted ({ 3.0, 2.5, 1.2, 1.0, 1.0, 1.2 }));
}

double drawLegato (Random& rng)
{
    const double centres[] = { 0.1, 0.5, 0.9 };
    return std::clamp (centres[rng.integer (0, 2)] + rng.normal (0, 0.08), 0.0, 1.0);
}

std::vector<int> drawChords (Random& rng, int bars, bool minor)
{
    static const std::vector<std::vector<int>> cadences { { 0, 3, 4, 0 }, { 0, 5, 1, 4 }, { 0, 4, 5, 3 },
                                                          { 0, 1, 4, 0 }, { 5, 3, 4, 0 }, { 0, 3, 0, 4 } };
    std::vector<int> chords;
    const auto& base = rng.pick (cadences);
    for (int b = 0; b < bars; ++b)
        chords.push_back (b + 4 >= bars ? base[std::size_t (4 - (bars - b))] : base[std::size_t (b % 4)]);
    return chords;
}

/** Draws a phrase following the previous one (meter and tempo usually continue). */
Phrase drawPhrase (Random& rng, const Phrase* previous)
{
    Phrase p;
    p.bpm = rng.logUniform (40, 200);
    if (previous != nullptr && rng.chance (0.7))
        p.bpm = std::clamp (previous->bpm * previous->accel * rng.uniform (0.88, 1.12), 40.0, 200.0);
    MeterChoice m = drawMeter (rng, p.bpm);
    if (previous != nullptr && rng.chance (0.75))
        m = { previous->numerator, previous->denominator, previous->beatsPerBar, previous->subdivision };
    if (m.numerator == 6)
        p.bpm = m.beatsPerBar == 2 ? std::clamp (p.bpm, 40.0, 90.0) : std::clamp (p.bpm, 90.0, 180.0);
    if (m.numerator == 4 && m.beatsPerBar == 4 && p.bpm > 150) // fast common time is conducted in two (alla breve)
    {
        m = { 4, 4, 2, 2 };
        p.bpm /= 2;
    }
    else if (m.numerator == 4 && m.beatsPerBar == 2) // alla breve continued: half notes at 70-100
        p.bpm = std::clamp (p.bpm, 70.0, 100.0);
    p.numerator = m.numerator;
    p.denominator = m.denominator;
    p.beatsPerBar = m.beatsPerBar;
    p.subdivision = m.subdivision;
    p.bars = rng.pick (std::vector<int> { 2, 4, 4, 4, 6, 8 });
    p.dynStart = previous != nullptr && rng.chance (0.6) ? previous->dynEnd : rng.uniform (0.05, 0.95);
    p.dynEnd = rng.chance (0.5) ? std::clamp (p.dynStart + rng.uniform (-0.5, 0.5), 0.05, 1.0) : p.dynStart;
    p.legato = drawLegato (rng);
    p.texture = drawTexture (rng);
    p.accel = rng.chance (0.15) ? rng.uniform (1.1, 1.3) : 1.0;
    p.ritard = rng.chance (0.35) ? rng.uniform (0.6, 0.85) : 1.0;
    p.rubato = rng.chance (0.5) ? rng.uniform (0.0, 0.06) : 0.0;
    p.fermata = rng.chance (0.15);
    p.generalPause = ! p.fermata && rng.chance (0.1);
    return p;
}

/** The beat duration at fraction f of the phrase (tempo, accelerando, final ritardando, rubato). */
double beatSeconds (const Phrase& p, int beat, int count, double rubatoPhase)
{
    const double f = count > 1 ? beat / double (count - 1) : 0.0;
    double bpm = p.bpm * (1.0 + (p.accel - 1.0) * f);
    const int ritBeats = p.beatsPerBar;
    if (beat >= count - ritBeats && p.ritard < 1.0)
        bpm *= 1.0 + (p.ritard - 1.0) * (beat - (count - ritBeats) + 1) / double (ritBeats);
    bpm *= 1.0 + p.rubato * std::sin (rubatoPhase + 0.9 * beat) * std::sin (0.37 * beat + 1.3 * rubatoPhase);
    return 60.0 / std::clamp (bpm, 40.0, 200.0);
}

Beat makeBeat (const Phrase& p, int bar, int index, double time, double duration, double dynamic)
{
    Beat b;
    b.time = time;
    b.duration = duration;
    b.bar = bar;
    b.index = index;
    b.beatsPerBar = p.beatsPerBar;
    b.dynamic = dynamic;
    b.legato = p.legato;
    b.tutti = p.texture == Texture::tutti;
    return b;
}

LeftHand leftHandFor (const Phrase& p, const Phrase* previous, int beat)
{
    if (beat < p.beatsPerBar && previous != nullptr && previous->texture != p.texture && p.texture != Texture::tutti)
        return LeftHand::cue;
    if (p.dynEnd > p.dynStart + 0.15)
        return LeftHand::crescendo;
    if (p.dynEnd < p.dynStart - 0.15)
        return LeftHand::diminuendo;
    return p.texture == Texture::tutti && p.dynStart > 0.6 ? LeftHand::mirror : LeftHand::rest;
}

/** Appends the phrase's beats from time t; returns the time after its last beat (including holds and pauses). */
double layBeats (Phrase& p, const Phrase* previous, double t, Random& rng, Score& score)
{
    const int count = p.bars * p.beatsPerBar;
    const double phase = rng.uniform (0, 6.283);
    if (p.entry)
    {
        Beat prep = makeBeat (p, -1, p.beatsPerBar - 1, t, beatSeconds (p, 0, count, phase), p.dynStart);
        prep.sounding = false;
        score.beats.push_back (prep);
        t += prep.duration;
    }
    p.firstBeat = int (score.beats.size());
    p.beatCount = count;
    for (int i = 0; i < count; ++i)
    {
        const double dyn = p.dynStart + (p.dynEnd - p.dynStart) * i / double (std::max (1, count - 1));
        Beat b = makeBeat (p, i / p.beatsPerBar, i % p.beatsPerBar, t, beatSeconds (p, i, count, phase), dyn);
        b.entry = p.entry && i == 0;
        b.left = leftHandFor (p, previous, i);
        score.beats.push_back (b);
        t += b.duration;
    }
    Beat& last = score.beats.back();
    if (p.fermata || p.final)
    {
        last.fermata = p.fermata || rng.chance (0.6);
        last.hold = last.fermata ? last.duration * rng.uniform (1.8, 4.0) : last.duration;
        t += last.hold - last.duration;
        last.duration = last.hold;
        if (last.fermata)
            score.fermatas.push_back (last.time);
    }
    last.last = p.fermata || p.final || p.generalPause;
    return t;
}

void addCurves (const Phrase& p, Score& score)
{
    if (score.meters.empty() || score.meters.back().numerator != p.numerator
        || score.meters.back().beatsPerBar != p.beatsPerBar)
        score.meters.push_back (
            { score.beats[std::size_t (p.firstBeat)].time, p.numerator, p.denominator, p.beatsPerBar });
    for (int i = p.firstBeat; i < p.firstBeat + p.beatCount; ++i)
    {
        const Beat& b = score.beats[std::size_t (i)];
        const bool held = b.hold > 0 && ! score.tempo.empty();
        score.tempo.push_back ({ b.time, held ? score.tempo.back().value : 60.0 / b.duration });
        score.dynamics.push_back ({ b.time, b.dynamic });
    }
}

/** Silent conducted beats of a general pause bar after the phrase; returns the new time. */
double layGeneralPause (const Phrase& p, double t, Score& score)
{
    const double beat = 60.0 / p.bpm;
    score.pauses.push_back ({ t, t + beat * p.beatsPerBar });
    for (int i = 0; i < p.beatsPerBar; ++i, t += beat)
    {
        Beat b = makeBeat (p, -1, i, t, beat, 0.0);
        b.sounding = false;
        score.beats.push_back (b);
    }
    return t;
}

} // namespace

Score composeScore (uint64_t seed, double seconds)
{
    Random rng (seed);
    Random notesRng = rng.fork (1);
    Score score;
    score.duration = seconds;
    Key key { 55 + rng.integer (0, 11), rng.chance (0.4) };
    static const char* names[] = { "C", "C#", "D", "Eb", "E", "F", "F#", "G", "Ab", "A", "Bb", "B" };
    score.key = std::string (names[key.tonic % 12]) + (key.minor ? " minor" : " major");
    score.instruments = chooseOrchestra (rng);

    const bool startsInside = rng.chance (0.5);
    const bool endsInside = rng.chance (0.4);
    const double endTarget = seconds - rng.uniform (2.0, 12.0);
    double t = startsInside ? -rng.uniform (1.0, 6.0) : rng.uniform (1.2, 4.0);
    score.renderStart = std::min (0.0, t);

    Phrase previous;
    bool havePrevious = false;
    bool needEntry = ! startsInside;
    while (t < seconds + 1.0)
    {
        Phrase p = drawPhrase (rng, havePrevious ? &previous : nullptr);
        p.chords = drawChords (rng, p.bars, key.minor);
        p.entry = needEntry;
        const double estimate = p.bars * p.beatsPerBar * 60.0 / p.bpm;
        p.final = endsInside && t + estimate >= endTarget;
        if (p.final)
            p.generalPause = false;
        const double end = layBeats (p, havePrevious ? &previous : nullptr, t, rng, score);
        addCurves (p, score);
        orchestratePhrase (p, key, notesRng, score);
        t = end;
        needEntry = p.fermata || p.generalPause;
        if (p.generalPause)
            t = layGeneralPause (p, t, score);
        else if (p.fermata)
            t += rng.uniform (0.15, 0.6);
        if (p.final)
        {
            score.pauses.push_back ({ t, seconds });
            break;
        }
        previous = p;
        havePrevious = true;
    }
    if (! startsInside)
        for (const Beat& b : score.beats)
            if (b.sounding)
            {
                score.pauses.insert (score.pauses.begin(), Span { 0.0, b.time });
                break;
            }
    return score;
}

} // namespace ictus::synth
