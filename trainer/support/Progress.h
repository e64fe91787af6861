#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ictus::cli
{

/** The units a task is counted in: "s of music" with one decimal, "steps", "clips". */
struct ProgressUnit
{
    std::string name; ///< after the amounts: "12.0 / 60.0 s of music", "120 / 5000 steps"
    int decimals = 0; ///< decimals of the amounts and of the rate
};

/** Shows a long task's progress in the units of the work: elapsed time, a rate and, once it can be estimated, an
    ETA; one line redrawn on a terminal, plain lines every 10 s otherwise (CI, logs); the end is written once. */
class Progress
{
public:
    /** A task of `total` units named `label`, drawn on out (null: silent). */
    Progress (std::string label, double total, ProgressUnit unit, std::FILE* out = stderr);

    /** Says that `done` units were finished before this task began (a resumed run): the rate counts from there. */
    void startFrom (double done);

    /** Reports that `done` units are finished, with an optional short status ("loss 0.0123"). */
    void update (double done, const std::string& status = {});

    /** Writes the final line (the amount done, the time it took, the rate); further updates are ignored. */
    void finish (const std::string& status = {});

    /** Whether the output is a terminal (one redrawn line) or not (plain lines). */
    bool isTerminal() const { return terminal; }

    /** Forces plain lines with the given interval between them (tests; a terminal's output stays redrawn). */
    void setPlainInterval (std::chrono::milliseconds interval) { plainInterval = interval; }

    /** The line a draw writes, without the terminal's control characters (what the user reads). */
    std::string describe (double done, double elapsedSeconds, const std::string& status, bool final) const;

private:
    using Clock = std::chrono::steady_clock;
    void draw (double done, const std::string& status, bool final);
    std::string amount (double value) const;

    std::string label;
    double total;
    ProgressUnit unit;
    std::FILE* out;
    bool terminal;
    bool finished = false, reported = false; ///< reported: update was called (finish ends at its amount)
    std::chrono::milliseconds plainInterval { 10000 };
    Clock::time_point start = Clock::now(), lastDraw {};
    double startDone = -1, lastDone = 0;
    double rateStartDone = 0; ///< startFrom's: what was done before (a resumed run) does not count in the rate
};

/** Formats seconds as "1h02m", "3m05s" or "12.3s". */
std::string formatDuration (double seconds);

/** Seconds since this process started (its exec, dynamic linking included), from /proc/self/stat to the clock tick;
    a negative number where the system does not say. */
double secondsSinceProcessStart();

/** The time each stage of a command took, printed as one line at the end ("time: model 0.16 s, ...; 2.31 s since
    the process started"). */
class StageTimes
{
public:
    /** Starts timing; the first stage, "start-up", is the time from the process's start until now (when known). */
    StageTimes();

    /** Ends the stage running since the last mark (or since construction) under this name. */
    void mark (const std::string& stage);

    /** The line: each stage, then the whole time since the process started (when known). */
    std::string line() const;

private:
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    std::string stages;
};

} // namespace ictus::cli
