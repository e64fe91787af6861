#include "support/Progress.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace ictus::cli
{

namespace
{
/** An ETA is only shown once the rate means something: a second of work and 1 % of the task behind it. */
constexpr double etaMinSeconds = 1.0, etaMinFraction = 0.01;
} // namespace

std::string formatDuration (double seconds)
{
    char text[32];
    if (seconds >= 3600)
        std::snprintf (text, sizeof text, "%dh%02dm", int (seconds / 3600), int (seconds / 60) % 60);
    else if (seconds >= 60)
        std::snprintf (text, sizeof text, "%dm%02ds", int (seconds / 60), int (seconds) % 60);
    else
        std::snprintf (text, sizeof text, "%.1fs", seconds);
    return text;
}

Progress::Progress (std::string labelIn, double totalIn, ProgressUnit unitIn, std::FILE* outIn)
    : label (std::move (labelIn)), total (totalIn), unit (std::move (unitIn)), out (outIn),
      terminal (outIn != nullptr && ::isatty (::fileno (outIn)) != 0)
{
}

std::string Progress::amount (double value) const
{
    char text[48];
    std::snprintf (text, sizeof text, "%.*f", unit.decimals, value);
    return text;
}

std::string Progress::describe (double done, double elapsed, const std::string& status, bool final) const
{
    const double worked = done - rateStartDone;
    const double rate = elapsed > 0 ? worked / elapsed : 0.0;
    std::string line = label + ": " + amount (done) + " / " + amount (total) + " " + unit.name;
    if (total > 0 && ! final)
        line += " (" + std::to_string (int (100.0 * done / total)) + "%)";
    line += final ? " in " + formatDuration (elapsed) : ", " + formatDuration (elapsed) + " elapsed";
    if (elapsed > 0 && worked > 0)
    {
        char text[64];
        std::snprintf (text, sizeof text, ", %.*f %s/s", std::max (unit.decimals, rate < 10 ? 1 : 0), rate,
                       unit.name.c_str());
        line += text;
    }
    if (! final && rate > 0 && elapsed >= etaMinSeconds && total > 0 && worked >= etaMinFraction * total)
        line += ", ETA " + formatDuration (std::max (0.0, total - done) / rate);
    if (! status.empty())
        line += ", " + status;
    return line;
}

void Progress::update (double done, const std::string& status)
{
    if (finished)
        return;
    lastDone = done, reported = true;
    if (startDone < 0)
        startDone = 0;
    const auto now = Clock::now();
    const auto interval = terminal ? std::chrono::milliseconds (200) : plainInterval;
    if (now - lastDraw < interval || (! terminal && done >= total))
        return; // the end is finish()'s to write, once
    lastDraw = now;
    draw (done, status, false);
}

void Progress::startFrom (double done)
{
    startDone = rateStartDone = lastDone = done;
}

void Progress::finish (const std::string& status)
{
    if (finished)
        return;
    if (startDone < 0)
        startDone = 0, rateStartDone = 0;
    draw (reported ? lastDone : total, status, true);
    finished = true;
}

void Progress::draw (double done, const std::string& status, bool final)
{
    if (out == nullptr)
        return;
    const double elapsed = std::chrono::duration<double> (Clock::now() - start).count();
    const auto line = describe (done, elapsed, status, final);
    if (terminal)
        std::fprintf (out, "\r%s\033[K%s", line.c_str(), final ? "\n" : "");
    else
        std::fprintf (out, "%s\n", line.c_str());
    std::fflush (out);
}

double secondsSinceProcessStart()
{
    std::ifstream stat ("/proc/self/stat"), uptime ("/proc/uptime");
    std::string text;
    std::getline (stat, text);
    const auto close = text.rfind (')'); // the command name may hold spaces; the fields after it do not
    double up = 0.0;
    if (close == std::string::npos || ! (uptime >> up))
        return -1.0;
    std::istringstream fields (text.substr (close + 2));
    std::string field;
    for (int i = 3; i <= 22 && fields >> field; ++i) // field 22: the start time in clock ticks after boot
        if (i == 22)
            return up - std::stod (field) / double (sysconf (_SC_CLK_TCK));
    return -1.0;
}

StageTimes::StageTimes()
{
    if (const double startUp = secondsSinceProcessStart(); startUp >= 0.0)
    {
        char text[48];
        std::snprintf (text, sizeof (text), "start-up %.2f s", startUp);
        stages = text;
    }
}

void StageTimes::mark (const std::string& stage)
{
    const auto now = std::chrono::steady_clock::now();
    char text[64];
    std::snprintf (text, sizeof (text), "%s%s %.2f s", stages.empty() ? "" : ", ", stage.c_str(),
                   std::chrono::duration<double> (now - last).count());
    stages += text;
    last = now;
}

std::string StageTimes::line() const
{
    const double whole = secondsSinceProcessStart();
    char text[96] = "";
    if (whole >= 0.0)
        std::snprintf (text, sizeof (text), "; %.2f s since the process started", whole);
    return "time: " + stages + text;
}

} // namespace ictus::cli
