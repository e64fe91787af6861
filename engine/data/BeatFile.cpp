#include "data/BeatFile.h"

#include "ictus/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace ictus
{
namespace
{
struct Line
{
    int number = 0;
    double time = 0.0;
    int position = 0; ///< 0 when the line gives none
};

std::vector<std::string> fieldsOf (std::string line)
{
    std::replace (line.begin(), line.end(), ',', ' ');
    std::istringstream in (line);
    std::vector<std::string> fields;
    for (std::string f; in >> f;)
        fields.push_back (f);
    return fields;
}

bool parseNumber (const std::string& s, double& value)
{
    char* end = nullptr;
    value = std::strtod (s.c_str(), &end);
    return end != s.c_str() && *end == '\0' && std::isfinite (value);
}

Error lineError (const std::string& source, int number, const std::string& problem, const std::string& expected,
                 const std::string& actual)
{
    return Error (source, "line " + std::to_string (number) + ": " + problem, expected, actual);
}

/** Whether a field is written as a place in the bar: one or two digits (Audacity writes its times with decimals). */
bool isWholeNumber (const std::string& s)
{
    return ! s.empty() && s.size() <= 2
           && std::all_of (s.begin(), s.end(), [] (char c) { return c >= '0' && c <= '9'; });
}

/** The position a line gives, 0 for none: "TIME POSITION", or Audacity's "START END [LABEL]" (the label a position
    when it is a whole number). */
int positionOf (const std::vector<std::string>& f, const std::string& source, int number)
{
    if (f.size() > 3)
        throw lineError (source, number, "too many fields", "TIME [POSITION] or START END [LABEL]",
                         std::to_string (f.size()) + " fields");
    if (f.size() == 1)
        return 0;
    double end = 0.0;
    const bool audacity = f.size() == 3 || ! isWholeNumber (f[1]);
    if (audacity && (isWholeNumber (f[1]) || ! parseNumber (f[1], end)))
        throw lineError (source, number, "the second field is neither a position in the bar nor an end time",
                         "TIME [POSITION] or START END [LABEL]", f[1]);
    const std::string label = audacity ? (f.size() == 3 ? f[2] : std::string()) : f[1];
    if (! isWholeNumber (label))
        return 0; // no label, or a text label
    const int position = std::stoi (label);
    if (position < 1)
        throw lineError (source, number, "the beat's position in its bar is not a whole number from 1",
                         "1, 2, ... (1 on downbeats)", label);
    return position;
}

Line parseLine (const std::vector<std::string>& f, const std::string& source, int number)
{
    Line line;
    line.number = number;
    if (! parseNumber (f[0], line.time) || line.time < 0)
        throw lineError (source, number, "not a beat time", "seconds from the audio's start (>= 0)", f[0]);
    line.position = positionOf (f, source, number);
    return line;
}

std::vector<Line> linesOf (const std::string& text, const std::string& source)
{
    std::vector<Line> lines;
    std::istringstream in (text);
    int number = 0;
    for (std::string raw; std::getline (in, raw);)
    {
        ++number;
        const auto f = fieldsOf (raw);
        if (! f.empty() && f[0][0] != '#')
            lines.push_back (parseLine (f, source, number));
    }
    return lines;
}

void checkOrder (const std::vector<Line>& lines, const std::string& source)
{
    if (lines.size() < 2)
        throw Error (source, "too few beats to follow", "at least two beats", std::to_string (lines.size()));
    const bool positioned = lines[0].position > 0;
    for (std::size_t i = 0; i < lines.size(); ++i)
    {
        const Line& l = lines[i];
        if ((l.position > 0) != positioned)
            throw lineError (source, l.number, "positions in the bar are given on some lines only",
                             "on every line or on none", positioned ? "none" : std::to_string (l.position));
        if (i == 0)
            continue;
        const Line& p = lines[i - 1];
        if (l.time <= p.time)
            throw lineError (source, l.number, "the beats do not rise", "a time after " + std::to_string (p.time),
                             std::to_string (l.time));
        if (positioned && l.position != 1 && l.position != p.position + 1)
            throw lineError (source, l.number, "the position does not continue the bar",
                             "1 or " + std::to_string (p.position + 1), std::to_string (l.position));
    }
}

/** Each beat's conducted beats per bar: the largest position of its bar; an unfinished last bar takes the one
    before. */
std::vector<int> barLengths (const std::vector<int>& index)
{
    std::vector<int> lengths (index.size());
    int previous = 0;
    for (std::size_t start = 0; start < index.size();)
    {
        std::size_t end = start + 1;
        while (end < index.size() && index[end] != 0)
            ++end;
        int length = index[end - 1] + 1;
        if (end == index.size() && start > 0 && previous > length)
            length = previous;
        std::fill (lengths.begin() + long (start), lengths.begin() + long (end), length);
        previous = length;
        start = end;
    }
    return lengths;
}
} // namespace

BeatGrid parseBeatList (const std::string& text, const std::string& source)
{
    const auto lines = linesOf (text, source);
    checkOrder (lines, source);
    BeatGrid grid;
    for (const Line& l : lines)
        grid.seconds.push_back (l.time);
    if (lines[0].position == 0)
        return grid;
    for (const Line& l : lines)
        grid.indexInBar.push_back (l.position - 1);
    grid.beatsPerBar = barLengths (grid.indexInBar);
    return grid;
}

BeatGrid readBeatFile (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    if (! in)
        throw Error (path, "cannot read the beat file");
    constexpr std::size_t largest = std::size_t (16) << 20; // a million beats' lines; more is not a beat list
    std::string text (largest + 1, '\0');
    in.read (text.data(), std::streamsize (text.size()));
    text.resize (std::size_t (in.gcount()));
    if (text.size() > largest)
        throw Error (path, "too large for a beat list (over 16 MiB)");
    const auto control =
        std::find_if (text.begin(), text.end(),
                      [] (char c) { return (unsigned char) c < 0x20 && c != '\n' && c != '\r' && c != '\t'; });
    if (control != text.end()) // a NUL or another control byte: binary, whose bytes no message should echo
        throw Error (path, "not a text file: a beat list is text, one beat's seconds per line");
    return parseBeatList (text, path);
}

std::string formatBeatList (const BeatGrid& grid)
{
    std::string text;
    char line[64];
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
    {
        if (grid.hasBars())
            std::snprintf (line, sizeof line, "%.3f %d\n", grid.seconds[i], grid.indexInBar[i] + 1);
        else
            std::snprintf (line, sizeof line, "%.3f\n", grid.seconds[i]);
        text += line;
    }
    return text;
}

BeatGrid shiftedBeats (const BeatGrid& grid, double by, double from)
{
    BeatGrid out;
    for (std::size_t i = 0; i < grid.seconds.size(); ++i)
        if (grid.seconds[i] + by >= from)
        {
            out.seconds.push_back (grid.seconds[i] + by);
            if (grid.hasBars())
            {
                out.indexInBar.push_back (grid.indexInBar[i]);
                out.beatsPerBar.push_back (grid.beatsPerBar[i]);
            }
        }
    return out;
}

} // namespace ictus
