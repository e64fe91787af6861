#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace ictus::cli
{

/** Shows a long task's progress: a bar with rate and ETA on a terminal, plain periodic lines otherwise (CI, logs). */
class Progress
{
public:
    /** A task of `total` units named `label`; `unit` names the units in the rate ("steps", "files"). */
    Progress (std::string label, int64_t total, std::string unit, std::FILE* out = stderr);

    /** Reports that `done` units are finished, with an optional short status ("loss 0.0123"). */
    void update (int64_t done, const std::string& status = {});

    /** Ends the bar at the last reported count (a final line); further updates are ignored. */
    void finish (const std::string& status = {});

    /** Whether the output is a terminal (bar) or not (plain lines). */
    bool isTerminal() const { return terminal; }

private:
    using Clock = std::chrono::steady_clock;
    void draw (int64_t done, const std::string& status, bool final);

    std::string label, unit;
    int64_t total;
    std::FILE* out;
    bool terminal;
    bool finished = false;
    Clock::time_point start = Clock::now(), lastDraw {};
    int64_t startDone = -1, lastDone = 0;
};

/** Formats seconds as "1h02m", "3m05s" or "12.3s". */
std::string formatDuration (double seconds);

} // namespace ictus::cli
