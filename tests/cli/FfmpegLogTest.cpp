// FFmpeg's messages through the CLI: each kind once with a count of its repeats, every one with --verbose.
#include "support/FfmpegLog.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

extern "C"
{
#include <libavutil/log.h>
}

using namespace ictus;
using namespace ictus::cli;

namespace
{
int lines (const std::string& text)
{
    return int (std::count (text.begin(), text.end(), '\n'));
}

/** What the CLI prints for a decoder that says the same thing three times and warns once. */
std::string printedFor (bool verbose)
{
    std::FILE* file = std::tmpfile();
    static bool flag;
    flag = verbose;
    installFfmpegLog (&flag, file);
    for (int bits : { 8, 12, 3 })
        av_log (nullptr, AV_LOG_ERROR, "Overread %d bits\n", bits);
    av_log (nullptr, AV_LOG_WARNING, "Could not update timestamps for skipped samples.\n");
    printFfmpegLogSummary();
    const auto text = test::writtenTo (file);
    av_log_set_callback (av_log_default_callback);
    std::fclose (file);
    return text;
}
} // namespace

TEST (FfmpegLog, PrintsEachKindOfMessageOnceAndCountsItsRepeats)
{
    const auto text = printedFor (false);
    EXPECT_EQ (lines (text), 2) << text;
    EXPECT_NE (text.find ("warning: FFmpeg (ffmpeg): Overread 8 bits\n"), std::string::npos) << text;
    EXPECT_NE (text.find ("said the same 2 more times (all of them with --verbose): Overread 8 bits"),
               std::string::npos)
        << text;
    EXPECT_EQ (text.find ("timestamps"), std::string::npos) << "warnings only with --verbose: " << text;
}

TEST (FfmpegLog, VerbosePrintsEveryMessageWarningsToo)
{
    const auto text = printedFor (true);
    EXPECT_EQ (lines (text), 4) << text;
    EXPECT_NE (text.find ("Overread 3 bits"), std::string::npos) << text;
    EXPECT_NE (text.find ("timestamps"), std::string::npos) << text;
    EXPECT_EQ (text.find ("more time"), std::string::npos) << text;
}
