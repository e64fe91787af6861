#include "support/FfmpegLog.h"

#include <cstdarg>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <utility>

extern "C"
{
#include <libavutil/log.h>
}

namespace ictus::cli
{

namespace
{
struct Seen
{
    std::string firstText;
    long repeats = 0;
};

std::mutex lock;
const bool* verboseFlag = nullptr;
std::FILE* output = stderr;
std::map<std::pair<std::string, std::string>, Seen> seen; ///< (emitter, format) -> its first text and repeats

std::string emitterOf (void* ptr)
{
    const AVClass* avc = ptr != nullptr ? *static_cast<AVClass**> (ptr) : nullptr;
    return avc != nullptr && avc->item_name != nullptr ? avc->item_name (ptr) : "ffmpeg";
}

void onMessage (void* ptr, int level, const char* format, va_list args)
{
    const bool verbose = verboseFlag != nullptr && *verboseFlag;
    if (level > (verbose ? AV_LOG_WARNING : AV_LOG_ERROR) || format == nullptr)
        return;
    char text[1024];
    std::vsnprintf (text, sizeof text, format, args);
    std::string message = text;
    while (! message.empty() && (message.back() == '\n' || message.back() == ' '))
        message.pop_back();
    if (message.empty())
        return;
    const auto emitter = emitterOf (ptr);
    std::lock_guard<std::mutex> guard (lock);
    auto& entry = seen[{ emitter, format }];
    const bool first = entry.firstText.empty() && entry.repeats == 0;
    if (first)
        entry.firstText = message;
    else
        ++entry.repeats;
    if (first || verbose)
        std::fprintf (output, "warning: FFmpeg (%s): %s\n", emitter.c_str(), message.c_str());
}
} // namespace

void installFfmpegLog (const bool* verbose, std::FILE* out)
{
    verboseFlag = verbose;
    output = out;
    av_log_set_level (AV_LOG_WARNING); // the callback decides what is shown
    av_log_set_callback (onMessage);
}

void printFfmpegLogSummary()
{
    std::lock_guard<std::mutex> guard (lock);
    const bool verbose = verboseFlag != nullptr && *verboseFlag;
    for (const auto& [key, entry] : seen)
        if (entry.repeats > 0 && ! verbose)
            std::fprintf (output,
                          "warning: FFmpeg (%s) said the same %ld more time%s (all of them with --verbose): %s\n",
                          key.first.c_str(), entry.repeats, entry.repeats == 1 ? "" : "s", entry.firstText.c_str());
    seen.clear();
    std::fflush (output);
}

} // namespace ictus::cli
