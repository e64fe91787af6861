// The notes of a composed clip: General MIDI orchestra, melody, accompaniment patterns, dynamics and articulation.
#include "synth/Composer.h"

#include <algorithm>
#include <cmath>

namespace ictus::synth::detail
{

int scaleKey (const Key& key, int degree)
{
    static const int major[] = { 0, 2, 4, 5, 7, 9, 11 };
    static const int minor[] = { 0, 2, 3, 5, 7, 8, 11 };
    const int octave = int (std::floor (degree / 7.0));
    const int step = degree - 7 * octave;
    return key.tonic + 12 * octave + (key.minor ? minor : major)[step];
}

std::vector<Instrument> chooseOrchestra (Random& rng)
{
    auto make = [&rng] (int ch, std::vector<int> programs, const char* name, int volumeLo, int volumeHi)
    {
        Instrument i;
        i.channel = ch;
        i.program = rng.pick (programs);
        i.volume = rng.integer (volumeLo, volumeHi);
        i.pan = std::clamp (int (rng.normal (64, 28)), 0, 127);
        i.reverbSend = rng.integer (10, 127);
        i.chorusSend = rng.chance (0.3) ? rng.integer (0, 50) : 0;
        i.name = name;
        return i;
    };
    return { make (channel::melody, { 40, 73, 68, 71, 56, 60, 48, 41 }, "melody", 85, 127),
             make (channel::pad, { 48, 49, 48, 44 }, "strings", 60, 115),
             make (channel::bass, { 42, 43, 42 }, "bass", 70, 120),
             make (channel::brass, { 61, 57, 60, 61 }, "brass", 55, 115),
             make (channel::winds, { 71, 70, 68, 73 }, "woodwinds", 55, 110),
             make (channel::timpani, { 47 }, "timpani", 70, 127),
             make (channel::pizzicato, { 45 }, "pizzicato", 70, 127),
             make (channel::counter, { 42, 70, 60, 41 }, "countermelody", 55, 110),
             make (channel::lowBrass, { 58, 57 }, "low brass", 50, 105) };
}

namespace
{

/** Places notes of one phrase on its conducted beats. */
class PhraseWriter
{
public:
    PhraseWriter (const Phrase& p, const Key& k, Random& r, Score& s) : phrase (p), key (k), rng (r), score (s) {}

    void write()
    {
        const std::vector<int> parts = activeParts();
        for (int ch : parts)
            writePart (ch);
        writeExpression (parts);
    }

private:
    const Phrase& phrase;
    const Key& key;
    Random& rng;
    Score& score;

    const Beat& beat (int i) const
    {
        return score.beats[std::size_t (phrase.firstBeat + std::clamp (i, 0, phrase.beatCount - 1))];
    }

    /** Seconds at a position in conducted beats from the phrase start. */
    double timeAt (double pos) const
    {
        const int i = std::min (int (std::floor (pos)), phrase.beatCount - 1);
        return beat (i).time + (pos - i) * beat (i).duration;
    }

    std::vector<int> activeParts()
    {
        using namespace channel;
        const double dyn = std::max (phrase.dynStart, phrase.dynEnd);
        switch (phrase.texture)
        {
            case Texture::tutti:
            {
                std::vector<int> parts { melody, pad, bass, winds, counter };
                if (dyn > 0.35)
                    parts.push_back (brass);
                if (dyn > 0.45 && rng.chance (0.8))
                    parts.push_back (timpani);
                if (dyn > 0.5)
                    parts.push_back (lowBrass);
                return parts;
            }
            case Texture::strings:
                return rng.chance (0.5) ? std::vector<int> { melody, pad, bass, counter }
                                        : std::vector<int> { melody, pad, bass };
            case Texture::winds:
                return { melody, winds, bass };
            case Texture::brass:
                return { melody, brass, lowBrass };
            case Texture::solo:
                return rng.chance (0.5) ? std::vector<int> { melody, pad } : std::vector<int> { melody };
            case Texture::pizzicato:
                return { melody, pizzicato };
        }
        return { melody };
    }

    int velocity (int i, double accent) const
    {
        const Beat& b = beat (i);
        return std::clamp (int (28 + 90 * b.dynamic + accent + rng.normal (0, 4)), 8, 127);
    }

    double accent (int i) const
    {
        const int index = beat (i).index;
        return index == 0 ? 10.0 : (index * 2 == beat (i).beatsPerBar ? 5.0 : 0.0);
    }

    /** Adds a note from position a to b (in beats), shortened by the articulation. */
    void note (int ch, int midiKey, double a, double b, int vel, double legato)
    {
        const double start = timeAt (a);
        double end = timeAt (b);
        const bool lastBeat = b >= phrase.beatCount - 1e-6;
        if (lastBeat)
            end = beat (phrase.beatCount - 1).time
                  + beat (phrase.beatCount - 1).duration * (phrase.fermata || phrase.final ? 1.0 : 0.95);
        else
            end = start + (end - start) * (legato > 0.6 ? 1.02 : legato > 0.3 ? 0.8 : 0.4);
        while (midiKey > 100)
            midiKey -= 12;
        while (midiKey < 28)
            midiKey += 12;
        score.notes.push_back ({ start, std::max (end, start + 0.06), ch, midiKey, vel });
    }

    int chordAt (int i) const
    {
        return phrase.chords[std::size_t (std::clamp (i / phrase.beatsPerBar, 0, phrase.bars - 1))];
    }

    void writePart (int ch)
    {
        using namespace channel;
        if (ch == melody)
            writeMelody (ch, 7, phrase.legato);
        else if (ch == counter)
            writeMelody (ch, -7, std::max (phrase.legato, 0.6));
        else if (ch == bass || ch == lowBrass)
            writeBass (ch, phrase.texture == Texture::pizzicato ? 0.1 : phrase.legato);
        else if (ch == timpani)
            writeTimpani (ch);
        else if (ch == pizzicato)
        {
            writeBass (ch, 0.1);
            writeChords (ch, 0.1);
        }
        else
            writeChords (ch, phrase.legato);
    }

    /** A stepwise melody, chord tones on strong beats, a long note on the last beat. */
    void writeMelody (int ch, int register_, double legato)
    {
        int degree = register_ + chordAt (0) + 2 * rng.integer (0, 2);
        for (int i = 0; i < phrase.beatCount;)
        {
            if (i == phrase.beatCount - 1 || beat (i).index == 0)
                degree = nearestChordTone (degree, chordAt (i));
            const std::vector<double> rhythm = drawRhythm (legato, phrase.beatCount - i);
            double pos = i;
            for (double length : rhythm)
            {
                note (ch, scaleKey (key, degree), pos, pos + length, velocity (i, accent (i)), legato);
                pos += length;
                degree = std::clamp (degree + rng.pick (std::vector<int> { -2, -1, -1, 1, 1, 2, 0, 3, -3 }),
                                     register_ - 3, register_ + 9);
            }
            i = int (std::lround (pos));
        }
    }

    int nearestChordTone (int degree, int root) const
    {
        for (int d = 0; d < 4; ++d)
            for (int s : { degree - d, degree + d })
                if (((s - root) % 7 + 7) % 7 % 2 == 0 && ((s - root) % 7 + 7) % 7 != 6)
                    return s;
        return degree;
    }

    /** Durations (in beats, summing to whole beats) for the next melodic cell. */
    std::vector<double> drawRhythm (double legato, int beatsLeft)
    {
        if (beatsLeft <= 1)
            return { 1.0 };
        if (phrase.subdivision == 3)
            return rng.pick (
                std::vector<std::vector<double>> { { 1.0 }, { 2.0 / 3, 1.0 / 3 }, { 1.0 / 3, 1.0 / 3, 1.0 / 3 } });
        if (legato > 0.6)
            return rng.pick (
                std::vector<std::vector<double>> { { 1.0 }, { 2.0 }, { 1.0 }, { 1.5, 0.5 }, { 0.5, 0.5 } });
        return rng.pick (std::vector<std::vector<double>> {
            { 0.5, 0.5 }, { 1.0 }, { 0.75, 0.25 }, { 0.5, 0.5 }, { 0.25, 0.25, 0.5 } });
    }

    /** Root on the downbeat, fifth on the bar's middle beat (2, 4, 6 beats), held or short. */
    void writeBass (int ch, double legato)
    {
        const int bpb = phrase.beatsPerBar;
        const int half = bpb % 2 == 0 ? bpb / 2 : bpb;
        for (int i = 0; i < phrase.beatCount; ++i)
        {
            const int index = beat (i).index;
            if (index != 0 && index != half && legato > 0.3)
                continue;
            const int root = chordAt (i) - 14;
            const int degree = index == 0 ? root : root + 4;
            const double length = legato > 0.3 ? (index == 0 ? std::min (half, bpb) : bpb - half) : 1.0;
            note (ch, scaleKey (key, degree), i, std::min<double> (i + length, phrase.beatCount),
                  velocity (i, accent (i) + 4), legato);
        }
    }

    /** Sustained chords per bar (legato) or short chords on the weak beats (oom-pah). */
    void writeChords (int ch, double legato)
    {
        const bool sustained = legato > 0.45;
        for (int i = 0; i < phrase.beatCount; ++i)
        {
            const int index = beat (i).index;
            if (sustained ? index != 0 : (index == 0 && i != phrase.beatCount - 1))
                continue;
            const double end = sustained ? std::min (i + phrase.beatsPerBar, phrase.beatCount) : i + 1.0;
            for (int voice : { 0, 2, 4 })
                note (ch, scaleKey (key, chordAt (i) + voice), i, end, velocity (i, accent (i) - 6), legato);
            if (phrase.subdivision == 3 && ! sustained)
                for (double sub : { 1.0 / 3, 2.0 / 3 })
                    note (ch, scaleKey (key, chordAt (i) + 2), i + sub, i + sub + 1.0 / 3, velocity (i, -10), legato);
        }
    }

    /** Strokes on downbeats; a roll into the end of a crescendo; the final beat. */
    void writeTimpani (int ch)
    {
        const int tonic = scaleKey (key, -14);
        for (int i = 0; i < phrase.beatCount; ++i)
        {
            if (beat (i).index == 0 || i == phrase.beatCount - 1)
                note (ch, (chordAt (i) == 4 ? scaleKey (key, -10) : tonic), i, i + 0.5, velocity (i, 14), 0.2);
        }
        if (phrase.dynEnd > phrase.dynStart + 0.2 && phrase.beatCount > 2)
            for (double pos = phrase.beatCount - 2; pos < phrase.beatCount - 1; pos += 0.125)
                note (ch, tonic, pos, pos + 0.1, std::clamp (int (40 + 60 * (pos - phrase.beatCount + 2)), 1, 127),
                      0.2);
    }

    /** Expression (CC 11) on every beat following the dynamics curve. */
    void writeExpression (const std::vector<int>& parts)
    {
        for (int i = 0; i < phrase.beatCount; ++i)
            for (int ch : parts)
                score.controls.push_back (
                    { beat (i).time - 0.01, ch, 11, std::clamp (int (78 + 49 * beat (i).dynamic), 0, 127) });
    }
};

} // namespace

void orchestratePhrase (const Phrase& phrase, const Key& key, Random& rng, Score& score)
{
    PhraseWriter (phrase, key, rng, score).write();
}

} // namespace ictus::synth::detail
