// The beats as files other software reads (exporters/BeatExporter.h): Audacity labels and a Standard MIDI File
// tempo map, read back here by a small SMF reader written from the format's specification.
#include "BeatExporter.h"
#include "ictus/Error.h"
#include "data/BeatFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

using namespace ictus;

namespace
{
/** What a DAW takes from a tempo map: tempo and time-signature events at their ticks, and the track's end. */
struct TempoMap
{
    int division = 0, format = -1, tracks = 0;
    std::map<uint32_t, uint32_t> tempo;    ///< tick -> microseconds per quarter
    std::map<uint32_t, int> timeSignature; ///< tick -> numerator (quarters: denominator 2^2)
    uint32_t end = 0;

    /** The time in seconds of a tick, by the tempo events before it. */
    double seconds (uint32_t tick) const
    {
        double s = 0, usPerQuarter = 500000;
        uint32_t at = 0;
        for (const auto& [t, us] : tempo)
        {
            if (t >= tick)
                break;
            s += (t - at) * usPerQuarter / division / 1e6;
            at = t, usPerQuarter = us;
        }
        return s + (tick - at) * usPerQuarter / division / 1e6;
    }
};

TempoMap readMidi (const std::vector<uint8_t>& b)
{
    auto u = [&] (std::size_t at, int n)
    {
        uint32_t v = 0;
        for (int i = 0; i < n; ++i)
            v = (v << 8) | b.at (at + std::size_t (i));
        return v;
    };
    TempoMap m;
    EXPECT_EQ (std::string (b.begin(), b.begin() + 4), "MThd");
    EXPECT_EQ (u (4, 4), 6u);
    m.format = int (u (8, 2)), m.tracks = int (u (10, 2)), m.division = int (u (12, 2));
    EXPECT_EQ (std::string (b.begin() + 14, b.begin() + 18), "MTrk");
    const std::size_t length = u (18, 4), endAt = 22 + length;
    EXPECT_EQ (endAt, b.size()) << "the track's length is the rest of the file";
    std::size_t at = 22;
    uint32_t tick = 0;
    auto vlq = [&]
    {
        uint32_t v = 0;
        uint8_t c;
        do
        {
            c = b.at (at++);
            v = (v << 7) | (c & 0x7F);
        } while (c & 0x80);
        return v;
    };
    while (at < endAt)
    {
        tick += vlq();
        EXPECT_EQ (b.at (at++), 0xFF) << "only meta events in a tempo map";
        const uint8_t type = b.at (at++);
        const uint32_t n = vlq();
        if (type == 0x51)
            m.tempo[tick] = u (at, 3);
        else if (type == 0x58)
        {
            m.timeSignature[tick] = b.at (at);
            EXPECT_EQ (b.at (at + 1), 2) << "quarters";
        }
        else if (type == 0x2F)
            m.end = tick;
        at += n;
    }
    return m;
}

/** Beats with a pickup (the first on beat 3 of 3/4), a ritardando, then 4/4 from bar 4. */
BeatGrid pieceWithPickupAndMeterChange()
{
    BeatGrid g;
    double t = 0.73, period = 0.5;
    auto add = [&] (int index, int perBar)
    {
        g.seconds.push_back (t);
        g.indexInBar.push_back (index);
        g.beatsPerBar.push_back (perBar);
        t += period;
        period *= 1.02;
    };
    add (2, 3);
    for (int bar = 0; bar < 2; ++bar)
        for (int i = 0; i < 3; ++i)
            add (i, 3);
    for (int bar = 0; bar < 3; ++bar)
        for (int i = 0; i < 4; ++i)
            add (i, 4);
    return g;
}
} // namespace

TEST (BeatExporter, TempoMapPutsEveryQuarterOnABeatToTheMicrosecond)
{
    const auto grid = pieceWithPickupAndMeterChange();
    const auto m = readMidi (tempoMapMidi (grid));
    EXPECT_EQ (m.format, 0);
    EXPECT_EQ (m.tracks, 1);
    ASSERT_EQ (m.division, 480);
    const uint32_t leadIn = 480; // 0.73 s: one quarter
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
        EXPECT_NEAR (m.seconds (leadIn + 480 * uint32_t (i)), grid.seconds[i], 2e-6) << "beat " << i;
    EXPECT_NEAR (m.seconds (0), 0.0, 1e-12);
    EXPECT_GT (m.end, leadIn + 480 * uint32_t (grid.seconds.size() - 1)) << "the track ends after the last beat";
}

TEST (BeatExporter, TempoMapBarsFollowTheGridsBarsAfterALeadIn)
{
    const auto m = readMidi (tempoMapMidi (pieceWithPickupAndMeterChange()));
    // lead-in bar of 1 quarter (0.73 s), the pickup's bar of the 1 beat left (same 1/4, so no event), 3/4 twice, 4/4
    const std::map<uint32_t, int> expected { { 0, 1 }, { 2 * 480, 3 }, { 8 * 480, 4 } };
    EXPECT_EQ (m.timeSignature, expected);
}

TEST (BeatExporter, TempoMapWithoutBarsIsInFourAndALongIntroGetsSeveralLeadInQuarters)
{
    BeatGrid g;
    for (int i = 0; i < 8; ++i)
        g.seconds.push_back (5.1 + 0.6 * i);
    const auto m = readMidi (tempoMapMidi (g));
    const std::map<uint32_t, int> expected { { 0, 3 }, { 3 * 480, 4 } }; // 5.1 s in three quarters of 1.7 s
    EXPECT_EQ (m.timeSignature, expected);
    for (std::size_t i = 0; i < g.seconds.size(); ++i)
        EXPECT_NEAR (m.seconds (3 * 480 + 480 * uint32_t (i)), g.seconds[i], 2e-6);
}

TEST (BeatExporter, AudacityLabelsReadBackAsTheSameGrid)
{
    const auto grid = pieceWithPickupAndMeterChange();
    const auto back = parseBeatList (audacityLabels (grid), "labels");
    ASSERT_EQ (back.seconds.size(), grid.seconds.size());
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
        EXPECT_NEAR (back.seconds[i], grid.seconds[i], 1e-6);
    EXPECT_EQ (back.indexInBar, grid.indexInBar);
    EXPECT_EQ (back.beatsPerBar, grid.beatsPerBar);
}

TEST (BeatExporter, RefusesGridsNoTempoMapCanSay)
{
    BeatGrid one { { 1.0 }, {}, {} }, backwards { { 1.0, 2.0, 1.5 }, {}, {} }, longGap { { 1.0, 20.0 }, {}, {} };
    EXPECT_THROW (tempoMapMidi (one), Error);
    EXPECT_THROW (tempoMapMidi (backwards), Error);
    EXPECT_THROW (tempoMapMidi (longGap), Error);
}

TEST (BeatExporter, WritesTheBeatListLabelsAndTempoMapBesideAStem)
{
    const auto dir = std::filesystem::temp_directory_path() / "ictus-beat-exporter-test";
    std::filesystem::create_directories (dir);
    const auto grid = pieceWithPickupAndMeterChange();
    const auto paths = exportBeats ((dir / "piece").string(), grid, "# test\n");
    ASSERT_EQ (paths.size(), 3u);
    const auto back = readBeatFile (paths[0]);
    EXPECT_EQ (back.indexInBar, grid.indexInBar);
    EXPECT_EQ (readBeatFile (paths[1]).seconds.size(), grid.seconds.size());
    std::ifstream midi (paths[2], std::ios::binary);
    const std::vector<uint8_t> bytes ((std::istreambuf_iterator<char> (midi)), std::istreambuf_iterator<char>());
    EXPECT_EQ (bytes, tempoMapMidi (grid));
    std::filesystem::remove_all (dir);
}
