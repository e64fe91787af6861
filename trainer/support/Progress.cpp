#include "support/Progress.h"

#include <unistd.h>

namespace ictus::cli
{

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

Progress::Progress (std::string labelIn, int64_t totalIn, std::string unitIn, std::FILE* outIn)
    : label (std::move (labelIn)), unit (std::move (unitIn)), total (totalIn), out (outIn),
      terminal (::isatty (::fileno (outIn)) != 0)
{
}

void Progress::update (int64_t done, const std::string& status)
{
    if (finished)
        return;
    lastDone = done;
    if (startDone < 0)
        startDone = done, start = Clock::now();
    const auto now = Clock::now();
    const auto interval = terminal ? std::chrono::milliseconds (200) : std::chrono::milliseconds (10000);
    if (now - lastDraw < interval && done < total)
        return;
    lastDraw = now;
    draw (done, status, false);
}

void Progress::finish (const std::string& status)
{
    if (finished)
        return;
    draw (lastDone > 0 ? lastDone : total, status, true);
    finished = true;
}

void Progress::draw (int64_t done, const std::string& status, bool final)
{
    const double elapsed = std::chrono::duration<double> (Clock::now() - start).count();
    const double rate = elapsed > 0 ? double (done - std::max<int64_t> (startDone, 0)) / elapsed : 0.0;
    const double eta = rate > 0 ? double (total - done) / rate : 0.0;
    const double fraction = total > 0 ? double (done) / double (total) : 1.0;
    char line[512];
    if (terminal)
    {
        const int width = 28, filled = int (fraction * width);
        std::string bar = std::string (std::size_t (filled), '#') + std::string (std::size_t (width - filled), '.');
        std::snprintf (line, sizeof line, "\r%s [%s] %lld/%lld %.2f %s/s ETA %s %s\033[K", label.c_str(), bar.c_str(),
                       (long long) done, (long long) total, rate, unit.c_str(), formatDuration (eta).c_str(), status.c_str());
        std::fputs (line, out);
        if (final)
            std::fputc ('\n', out);
    }
    else
    {
        std::snprintf (line, sizeof line, "%s: %lld/%lld (%.0f%%) %.2f %s/s ETA %s %s\n", label.c_str(), (long long) done,
                       (long long) total, fraction * 100.0, rate, unit.c_str(), formatDuration (eta).c_str(), status.c_str());
        std::fputs (line, out);
    }
    std::fflush (out);
}

} // namespace ictus::cli
