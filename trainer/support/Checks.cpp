#include "support/Checks.h"

#include "core/Format.h"

#include <cmath>

namespace ictus::cli
{

namespace
{
/** The value the user typed, or an error string when it is not a number. */
bool parseNumber (const std::string& text, double& value)
{
    try
    {
        std::size_t used = 0;
        value = std::stod (text, &used);
        return used == text.size() && std::isfinite (value);
    }
    catch (const std::exception&)
    {
        return false;
    }
}

CLI::Validator numberCheck (std::string description, std::function<std::string (double, const std::string&)> judge)
{
    return CLI::Validator (
        [judge] (std::string& text) -> std::string
        {
            double value = 0;
            if (! parseNumber (text, value))
                return "must be a number, got '" + text + "'";
            return judge (value, text);
        },
        std::move (description));
}
} // namespace

CLI::Validator positive()
{
    return numberCheck ("POSITIVE", [] (double v, const std::string& text)
                        { return v > 0 ? std::string() : "must be positive, got " + text; });
}

CLI::Validator nonNegative()
{
    return numberCheck ("NONNEGATIVE", [] (double v, const std::string& text)
                        { return v >= 0 ? std::string() : "must be 0 or more, got " + text; });
}

CLI::Validator between (double low, double high)
{
    const auto lo = formatNumber (low, 6), hi = formatNumber (high, 6);
    return numberCheck (
        "[" + lo + " - " + hi + "]", [=] (double v, const std::string& text)
        { return v >= low && v <= high ? std::string() : "must be from " + lo + " to " + hi + ", got " + text; });
}

} // namespace ictus::cli
