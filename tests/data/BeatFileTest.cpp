#include "ictus/Error.h"
#include "data/BeatFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

using namespace ictus;

namespace
{
/** The message of the error parseBeatList throws for text, or "" when it throws none. */
std::string errorOf (const std::string& text)
{
    try
    {
        parseBeatList (text, "beats.txt");
    }
    catch (const Error& e)
    {
        return e.what();
    }
    return {};
}
} // namespace

TEST (BeatFile, TimesAloneGiveBeatsWithoutBars)
{
    const auto grid = parseBeatList ("# tapped\n0.5\n\n1.25\n2.0\n", "beats.txt");
    EXPECT_EQ (grid.seconds, (std::vector<double> { 0.5, 1.25, 2.0 }));
    EXPECT_FALSE (grid.hasBars());
}

TEST (BeatFile, PositionsGiveEachBeatsPlaceAndItsBarsLength)
{
    // a pickup of two beats into 4/4, a bar of 3/4, then an unfinished last bar, separated by tabs and commas
    const auto grid =
        parseBeatList ("0.1\t3\n0.6\t4\n1.1 1\n1.6 2\n2.1 3\n2.6 4\n3.1,1\n3.6,2\n4.1,3\n4.6 1\n5.1 2\n", "beats.txt");
    ASSERT_TRUE (grid.hasBars());
    EXPECT_EQ (grid.indexInBar, (std::vector<int> { 2, 3, 0, 1, 2, 3, 0, 1, 2, 0, 1 }));
    EXPECT_EQ (grid.beatsPerBar, (std::vector<int> { 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3 }));
}

TEST (BeatFile, AudacityLabelsAreReadWithTheLabelAsThePosition)
{
    const auto labelled =
        parseBeatList ("1.000000\t1.000000\t1\n1.500000\t1.500000\t2\n2.000000\t2.000000\t1\n", "labels.txt");
    EXPECT_EQ (labelled.seconds, (std::vector<double> { 1.0, 1.5, 2.0 }));
    EXPECT_EQ (labelled.beatsPerBar, (std::vector<int> { 2, 2, 2 }));
    const auto plain = parseBeatList ("1.000000\t1.000000\n2.000000\t2.000000\n", "labels.txt");
    EXPECT_EQ (plain.seconds, (std::vector<double> { 1.0, 2.0 }));
    EXPECT_FALSE (plain.hasBars()) << "an end time written with decimals is not a position";
}

TEST (BeatFile, WhatItWritesReadsBackTheSame)
{
    BeatGrid grid { { 0.25, 0.75, 1.25, 1.75 }, { 1, 2, 0, 1 }, { 3, 3, 3, 3 } };
    const auto back = parseBeatList (formatBeatList (grid), "written");
    EXPECT_EQ (back.seconds, grid.seconds);
    EXPECT_EQ (back.indexInBar, grid.indexInBar);
    EXPECT_EQ (back.beatsPerBar, grid.beatsPerBar);
    EXPECT_FALSE (parseBeatList (formatBeatList (BeatGrid { { 1.0, 2.0 }, {}, {} }), "written").hasBars());
}

TEST (BeatFile, BadListsAreRefusedNamingTheFileAndTheLine)
{
    EXPECT_NE (errorOf ("0.5\nsoon\n").find ("beats.txt"), std::string::npos);
    EXPECT_NE (errorOf ("0.5\nsoon\n").find ("line 2"), std::string::npos);
    EXPECT_NE (errorOf ("1.0\n0.5\n").find ("do not rise"), std::string::npos);
    EXPECT_NE (errorOf ("1.0 1\n1.5\n").find ("some lines only"), std::string::npos);
    EXPECT_NE (errorOf ("1.0 1\n1.5 3\n").find ("does not continue the bar"), std::string::npos);
    EXPECT_NE (errorOf ("1.0 0\n1.5 1\n").find ("whole number from 1"), std::string::npos);
    EXPECT_NE (errorOf ("1.0\n").find ("too few beats"), std::string::npos);
    EXPECT_NE (errorOf ("-1.0\n1.0\n").find ("not a beat time"), std::string::npos);
    EXPECT_NE (errorOf ("1 1 1 1\n2 2 2 2\n").find ("too many fields"), std::string::npos);
    EXPECT_THROW (readBeatFile ("/nonexistent/beats.txt"), Error);
}

TEST (BeatFile, ShiftingMovesBeatsAndBarsAndDropsThoseBeforeTheStart)
{
    const BeatGrid grid { { 1.0, 2.0, 3.0 }, { 0, 1, 0 }, { 2, 2, 2 } };
    const auto moved = shiftedBeats (grid, -1.5, 0.0);
    EXPECT_EQ (moved.seconds, (std::vector<double> { 0.5, 1.5 }));
    EXPECT_EQ (moved.indexInBar, (std::vector<int> { 1, 0 }));
}

TEST (BeatFile, ABinaryFileIsRefusedAsNotTextWithoutEchoingItsBytes)
{
    const auto path = std::string (::testing::TempDir()) + "ictus-beats-binary.txt";
    {
        std::ofstream out (path, std::ios::binary);
        out << "0.5\n1.0\n" << '\x01' << "\xff\xfe garbage";
    }
    try
    {
        readBeatFile (path);
        ADD_FAILURE() << "a binary file was read as beats";
    }
    catch (const Error& e)
    {
        const std::string message = e.what();
        EXPECT_NE (message.find ("not a text file"), std::string::npos) << message;
        EXPECT_EQ (message.find ('\x01'), std::string::npos) << "no raw bytes in the message";
    }
    std::remove (path.c_str());
}
