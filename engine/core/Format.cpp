#include "core/Format.h"

#include <cstdio>

namespace ictus
{

std::string formatNumber (double value, int decimals)
{
    char text[64];
    std::snprintf (text, sizeof text, "%.*f", decimals, value);
    std::string s = text;
    if (s.find ('.') != std::string::npos)
    {
        s.erase (s.find_last_not_of ('0') + 1);
        if (s.back() == '.')
            s.pop_back();
    }
    return s == "-0" ? "0" : s;
}

} // namespace ictus
