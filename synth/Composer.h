#pragma once

#include "synth/Random.h"
#include "synth/Score.h"

#include <vector>

/** Internals of composeScore shared by its two source files (timeline and orchestration). */
namespace ictus::synth::detail
{

/** Which part of the orchestra plays a phrase. */
enum class Texture
{
    tutti,
    strings,
    winds,
    brass,
    solo,
    pizzicato
};

/** One phrase of the piece: its meter, tempo, dynamics, articulation, texture and how it ends. */
struct Phrase
{
    int numerator = 4, denominator = 4;
    int beatsPerBar = 4; ///< conducted beats per bar
    int subdivision = 1; ///< notated units per conducted beat (3 for 6/8 in 2, 2 for 4/4 alla breve)
    int bars = 4;
    double bpm = 100;    ///< conducted beats per minute at the start
    double accel = 1.0;  ///< tempo factor reached at the end (accelerando > 1)
    double ritard = 1.0; ///< tempo factor reached on the last beat (ritardando < 1)
    double rubato = 0.0; ///< relative amplitude of smooth tempo wobble
    double dynStart = 0.5, dynEnd = 0.5;
    double legato = 0.5;
    Texture texture = Texture::tutti;
    bool fermata = false;      ///< last beat held
    bool generalPause = false; ///< one silent bar follows
    bool final = false;        ///< the piece ends with this phrase
    bool entry = false;        ///< starts after silence
    int firstBeat = 0;         ///< index of its first beat in Score::beats
    int beatCount = 0;
    std::vector<int> chords; ///< scale degree of the chord per bar
};

/** The key of the piece. */
struct Key
{
    int tonic = 62; ///< MIDI key of the tonic near middle C
    bool minor = false;
};

/** Channel numbers of the orchestra (fixed per clip; the programs vary). */
namespace channel
{
constexpr int melody = 0, pad = 1, bass = 2, brass = 3, winds = 4, timpani = 5, pizzicato = 6, counter = 7,
              lowBrass = 8;
} // namespace channel

/** The MIDI key of scale degree `degree` (any integer, 0 = tonic) in the given octave shift. */
int scaleKey (const Key& key, int degree);

/** Chooses the programs and mix of every channel. */
std::vector<Instrument> chooseOrchestra (Random& rng);

/** Writes the notes and expression controls of one phrase into the score. */
void orchestratePhrase (const Phrase& phrase, const Key& key, Random& rng, Score& score);

} // namespace ictus::synth::detail
