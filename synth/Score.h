#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ictus::synth
{

/** One MIDI note of the score, in seconds of the clip (times may start before 0: the clip can begin mid-piece). */
struct Note
{
    double start = 0, end = 0;
    int channel = 0, key = 60, velocity = 80;
};

/** One MIDI controller change (expression, volume, pan, reverb send) at a time in seconds. */
struct Control
{
    double time = 0;
    int channel = 0, controller = 11, value = 127;
};

/** The instrument on one MIDI channel (General MIDI program) with its mix settings. */
struct Instrument
{
    int channel = 0, program = 48;
    int volume = 100, pan = 64, reverbSend = 40, chorusSend = 0;
    std::string name;
};

/** How the conductor's left hand should behave over a span of the score. */
enum class LeftHand
{
    rest,
    mirror,
    crescendo,
    diminuendo,
    cue
};

/** One conducted beat: when the ictus sounds and what the conductor must show there. */
struct Beat
{
    double time = 0;       ///< seconds (the sound's beat; the gesture may lead it)
    double duration = 0.5; ///< seconds until the next beat of the same bar flow
    int bar = 0;           ///< bar number in the piece
    int index = 0;         ///< position in the bar, 0 = downbeat
    int beatsPerBar = 4;   ///< conducted beats in this bar (2, 3, 4 or 6)
    double dynamic = 0.5;  ///< loudness 0 (pp) .. 1 (ff)
    double legato = 0.5;   ///< 0 staccato .. 1 legato
    bool tutti = false;    ///< full orchestra sounding
    bool sounding = true;  ///< music plays on this beat (false in general pauses and preparatory beats)
    bool fermata = false;  ///< the beat is held (the next beat follows after the hold)
    double hold = 0;       ///< fermata hold in seconds (0 otherwise)
    bool entry = false;    ///< first sounding beat after silence (needs a preparatory beat)
    bool last = false;     ///< last sounding beat before silence (needs a release)
    LeftHand left = LeftHand::rest;
};

/** A stretch of constant meter, conducted in a constant number of beats per bar. */
struct MeterSpan
{
    double start = 0;
    int numerator = 4, denominator = 4;
    int beatsPerBar = 4; ///< conducted beats per bar (2 for 6/8 in two and for 4/4 alla breve)
};

/** A point of the tempo curve (conducted beats per minute) or of the dynamics curve (0..1, with its marking). */
struct CurvePoint
{
    double time = 0, value = 0;
};

/** A span of time, e.g. a general pause or the silence before the first entry. */
struct Span
{
    double start = 0, end = 0;
};

/** A composed clip: what FluidSynth plays and the ground truth the conductor follows and truth.json stores. */
struct Score
{
    double duration = 60.0;   ///< clip length in seconds
    double renderStart = 0.0; ///< where rendering starts (<= 0: a clip cut from inside a piece)
    std::vector<Instrument> instruments;
    std::vector<Note> notes;
    std::vector<Control> controls;
    std::vector<Beat> beats; ///< every conducted beat, sounding or not, in time order
    std::vector<MeterSpan> meters;
    std::vector<CurvePoint> tempo;    ///< bpm per conducted beat
    std::vector<CurvePoint> dynamics; ///< 0..1 per beat
    std::vector<Span> pauses;         ///< general pauses (and leading / trailing silence)
    std::vector<double> fermatas;     ///< times of held beats
    std::string key;                  ///< e.g. "D minor"
};

/** The marking for a dynamic level 0..1: pp, p, mp, mf, f, ff. */
const char* dynamicMarking (double level);

/** Composes a clip of the given length from a seed (orchestral texture, meters, tempo, dynamics, articulation). */
Score composeScore (uint64_t seed, double seconds = 60.0);

} // namespace ictus::synth
