// The command line's progress lines: in the units of the work, an ETA only once it can be estimated, the end once.
#include "support/Progress.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>

using namespace ictus;
using namespace ictus::cli;

namespace
{
int countOf (const std::string& text, const std::string& what)
{
    int n = 0;
    for (auto at = text.find (what); at != std::string::npos; at = text.find (what, at + 1))
        ++n;
    return n;
}
} // namespace

TEST (Progress, SaysTheAmountInTheUnitsOfTheWorkWithRateAndEta)
{
    std::FILE* file = std::tmpfile();
    Progress progress ("generating", 60.0, { "s of music", 1 }, file);
    progress.update (0.0);
    const auto line = progress.describe (30.0, 10.0, {}, false);
    EXPECT_NE (line.find ("generating: 30.0 / 60.0 s of music (50%)"), std::string::npos) << line;
    EXPECT_NE (line.find ("10.0s elapsed"), std::string::npos) << line;
    EXPECT_NE (line.find ("3.0 s of music/s"), std::string::npos) << line;
    EXPECT_NE (line.find ("ETA 10.0s"), std::string::npos) << line;
    std::fclose (file);
}

TEST (Progress, ShowsNoEtaBeforeItCanBeEstimated)
{
    std::FILE* file = std::tmpfile();
    Progress progress ("train", 5000, { "steps" }, file);
    progress.setPlainInterval (std::chrono::milliseconds (0));
    progress.update (0);
    const auto first = test::writtenTo (file);
    EXPECT_NE (first.find ("train: 0 / 5000 steps"), std::string::npos) << first;
    EXPECT_EQ (first.find ("ETA"), std::string::npos) << "no rate is known at the start: " << first;
    EXPECT_EQ (progress.describe (10, 0.5, {}, false).find ("ETA"), std::string::npos)
        << "half a second is too little to estimate from";
    EXPECT_EQ (progress.describe (10, 30.0, {}, false).find ("ETA"), std::string::npos)
        << "0.2 % of the task is too little";
    EXPECT_NE (progress.describe (500, 30.0, {}, false).find ("ETA"), std::string::npos);
    std::fclose (file);
}

TEST (Progress, WritesTheEndOnceWithTheTimeItTook)
{
    std::FILE* file = std::tmpfile();
    Progress progress ("synth-data", 3, { "clips" }, file);
    progress.setPlainInterval (std::chrono::milliseconds (0));
    for (int i = 1; i <= 3; ++i)
        progress.update (i);
    progress.finish();
    progress.finish();
    progress.update (3);
    const auto text = test::writtenTo (file);
    EXPECT_EQ (countOf (text, "3 / 3 clips"), 1) << text;
    EXPECT_EQ (countOf (text, "\n"), 3) << "two progress lines and one final line: " << text;
    EXPECT_NE (text.find ("3 / 3 clips in "), std::string::npos) << text;
    std::fclose (file);
}

TEST (Progress, CountsTheRateFromWhereAResumedRunStarted)
{
    std::FILE* file = std::tmpfile();
    Progress progress ("train", 5000, { "steps" }, file);
    progress.startFrom (2500);
    const auto line = progress.describe (3000, 10.0, "loss 0.1", false);
    EXPECT_NE (line.find (", 50 steps/s"), std::string::npos) << "500 steps in 10 s, not 3000: " << line;
    EXPECT_NE (line.find ("ETA 40.0s"), std::string::npos) << line;
    EXPECT_NE (line.find ("loss 0.1"), std::string::npos) << line;
    std::fclose (file);
}

TEST (Progress, TheTimeItTookCountsFromTheStartNotFromTheFirstReport)
{
    std::FILE* file = std::tmpfile();
    Progress progress ("generating", 8, { "s of music", 1 }, file);
    std::this_thread::sleep_for (std::chrono::milliseconds (250)); // the work before the first report (one window)
    progress.update (8);
    progress.finish();
    const auto text = test::writtenTo (file);
    EXPECT_EQ (text.find ("in 0.0s"), std::string::npos) << text;
    EXPECT_EQ (text.find ("in 0.1s"), std::string::npos) << text;
    std::fclose (file);
}
