#include "BeatExporter.h"

#include "core/AtomicFile.h"
#include "ictus/Error.h"
#include "data/BeatFile.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace ictus
{

namespace
{
constexpr int ticksPerQuarter = 480;

/** A MIDI track's events, each after a delta time in ticks. */
class Track
{
public:
    void meta (uint32_t delta, uint8_t type, const std::vector<uint8_t>& data)
    {
        variableLength (delta);
        bytes.insert (bytes.end(), { 0xFF, type });
        variableLength (uint32_t (data.size()));
        bytes.insert (bytes.end(), data.begin(), data.end());
    }

    void tempo (uint32_t delta, uint32_t microsecondsPerQuarter)
    {
        check (microsecondsPerQuarter >= 1 && microsecondsPerQuarter <= 0xFFFFFF,
               "tempo map: a beat of " + std::to_string (microsecondsPerQuarter / 1e6)
                   + " s is longer than MIDI's longest quarter (16.7 s)");
        meta (delta, 0x51,
              { uint8_t (microsecondsPerQuarter >> 16), uint8_t (microsecondsPerQuarter >> 8),
                uint8_t (microsecondsPerQuarter) });
    }

    void timeSignature (uint32_t delta, int beats) { meta (delta, 0x58, { uint8_t (beats), 2, 24, 8 }); }

    std::vector<uint8_t> bytes;

private:
    void variableLength (uint32_t v)
    {
        uint8_t groups[5];
        int n = 0;
        do
            groups[n++] = uint8_t (v & 0x7F);
        while ((v >>= 7) != 0);
        while (n-- > 0)
            bytes.push_back (uint8_t (groups[n] | (n > 0 ? 0x80 : 0)));
    }
};

void bigEndian (std::vector<uint8_t>& out, uint32_t v, int bytes)
{
    for (int i = bytes - 1; i >= 0; --i)
        out.push_back (uint8_t (v >> (8 * i)));
}

/** Microseconds from the audio's start, rounded once, so that tempo events summed give every beat exactly. */
uint32_t between (double from, double to)
{
    return uint32_t (std::llround (to * 1e6) - std::llround (from * 1e6));
}

void checkGrid (const BeatGrid& grid)
{
    check (grid.seconds.size() >= 2, "tempo map: fewer than two beats");
    for (std::size_t i = 1; i < grid.seconds.size(); ++i)
        check (grid.seconds[i] > grid.seconds[i - 1],
               "tempo map: beat " + std::to_string (i + 1) + " does not come after the one before");
    check (grid.seconds.front() >= 0.0, "tempo map: a beat before the audio's start");
}
} // namespace

std::string audacityLabels (const BeatGrid& grid)
{
    std::string out;
    char line[96];
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
    {
        if (grid.hasBars())
            std::snprintf (line, sizeof line, "%.6f\t%.6f\t%d\n", grid.seconds[i], grid.seconds[i],
                           grid.indexInBar[i] + 1);
        else
            std::snprintf (line, sizeof line, "%.6f\t%.6f\t\n", grid.seconds[i], grid.seconds[i]);
        out += line;
    }
    return out;
}

std::vector<uint8_t> tempoMapMidi (const BeatGrid& grid)
{
    checkGrid (grid);
    Track track;
    const std::string name = "Ictus tempo map";
    track.meta (0, 0x03, std::vector<uint8_t> (name.begin(), name.end()));
    uint32_t delta = 0;
    const double first = grid.seconds.front();
    // the lead-in: one bar of quarters of at most 2 s from the audio's start to the first beat
    const int leadIn = std::llround (first * 1e6) > 0 ? int (std::max (1.0, std::ceil (first / 2.0 - 1e-9))) : 0;
    check (leadIn <= 255, "tempo map: the first beat comes after more than 510 s");
    if (leadIn > 0)
    {
        track.timeSignature (0, leadIn);
        uint32_t done = 0;
        for (int q = 0; q < leadIn; ++q)
        {
            const uint32_t until = uint32_t (std::llround (first * 1e6 * (q + 1) / leadIn));
            track.tempo (q == 0 ? 0 : ticksPerQuarter, until - done);
            done = until;
        }
        delta = ticksPerQuarter;
    }
    int meter = leadIn; // the numerator of the time signature in force (0: none yet)
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
    {
        const bool bars = grid.hasBars();
        if (i == 0 || (bars && grid.indexInBar[i] == 0))
        {
            const int beats = bars ? grid.beatsPerBar[i] - grid.indexInBar[i] : 4; // a bar entered part way: its rest
            if (beats != meter)
            {
                track.timeSignature (delta, beats);
                delta = 0;
                meter = beats;
            }
        }
        const std::size_t next = i + 1 < grid.seconds.size() ? i + 1 : i;
        track.tempo (delta, next > i ? between (grid.seconds[i], grid.seconds[next])
                                     : between (grid.seconds[i - 1], grid.seconds[i]));
        delta = ticksPerQuarter;
    }
    track.meta (delta, 0x2F, {});
    std::vector<uint8_t> out { 'M', 'T', 'h', 'd' };
    bigEndian (out, 6, 4);
    bigEndian (out, 0, 2);
    bigEndian (out, 1, 2);
    bigEndian (out, ticksPerQuarter, 2);
    out.insert (out.end(), { 'M', 'T', 'r', 'k' });
    bigEndian (out, uint32_t (track.bytes.size()), 4);
    out.insert (out.end(), track.bytes.begin(), track.bytes.end());
    return out;
}

std::vector<std::string> exportBeats (const std::string& stem, const BeatGrid& grid, const std::string& header)
{
    const auto midi = tempoMapMidi (grid);
    const std::vector<std::string> paths { stem + ".beats.txt", stem + ".labels.txt", stem + ".tempo.mid" };
    writeTextAtomically (paths[0], header + formatBeatList (grid));
    writeTextAtomically (paths[1], audacityLabels (grid));
    writeFileAtomically (paths[2],
                         [&] (const std::string& temp)
                         {
                             std::ofstream file (temp, std::ios::binary);
                             file.write (reinterpret_cast<const char*> (midi.data()), std::streamsize (midi.size()));
                             check (bool (file), "tempo map: could not write " + paths[2]);
                         });
    return paths;
}

} // namespace ictus
