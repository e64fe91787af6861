#include "support/Checks.h"

#include "core/Format.h"
#include "ictus/Error.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <unistd.h>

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

CLI::Validator evenBetween (int low, int high)
{
    const auto lo = std::to_string (low), hi = std::to_string (high);
    return numberCheck ("EVEN in [" + lo + " - " + hi + "]",
                        [=] (double v, const std::string& text)
                        {
                            if (v < low || v > high || v != std::floor (v))
                                return "must be a whole number from " + lo + " to " + hi + ", got " + text;
                            return std::fmod (v, 2.0) == 0.0
                                       ? std::string()
                                       : "must be even (H.264 video needs even sizes), got " + text;
                        });
}

CLI::Validator seedValue()
{
    return CLI::Validator (
        [] (std::string& text) -> std::string
        {
            const std::string largest = "18446744073709551615";
            const bool digits = ! text.empty() && text.find_first_not_of ("0123456789") == std::string::npos;
            const auto trimmed = digits ? text.substr (std::min (text.find_first_not_of ('0'), text.size() - 1)) : "";
            if (! digits || trimmed.size() > largest.size() || (trimmed.size() == largest.size() && trimmed > largest))
                return "must be a whole number from 0 to " + largest + ", got " + text;
            return {};
        },
        "UINT64");
}

bool sameFile (const std::string& a, const std::string& b)
{
    std::error_code ec;
    return std::filesystem::exists (a, ec) && std::filesystem::exists (b, ec) && std::filesystem::equivalent (a, b, ec);
}

void refuseOverwritingInput (const std::vector<std::string>& outputs, const std::string& input, const std::string& what)
{
    for (const auto& out : outputs)
        if (sameFile (out, input))
            throw Error (out, "would overwrite the " + what + " it is made from (" + input + "): give another --out");
}

void checkOutputFolder (const std::string& folder)
{
    namespace fs = std::filesystem;
    if (folder.empty())
        throw Error ("--out: an empty name is not a folder");
    std::error_code ec;
    const auto wanted = fs::absolute (folder, ec);
    auto place = wanted, missing = fs::path();
    while (! place.empty() && ! fs::exists (place, ec) && place.has_parent_path() && place.parent_path() != place)
        missing = place, place = place.parent_path(); // the nearest folder above it that exists (the rest made later)
    if (fs::exists (place, ec) && ! fs::is_directory (place, ec))
        throw Error (place.string(), place == wanted
                                         ? "the output folder is a file"
                                         : "a file stands where the output folder " + folder + " would be made");
    if (::access (place.c_str(), W_OK) != 0)
        throw Error (place.string(), std::string ("cannot write in the output folder: ") + std::strerror (errno));
    if (missing.empty())
        return;
    if (fs::create_directory (missing, ec)) // tried, then taken away again: a refusal leaves nothing behind
        fs::remove (missing, ec);
    else if (ec)
        throw Error (missing.string(), "cannot make the output folder: " + ec.message());
}

std::string folderOf (const std::string& file)
{
    const auto folder = std::filesystem::path (file).parent_path();
    return folder.empty() ? "." : folder.string();
}

void makeFolderFor (const std::string& file)
{
    std::error_code ec;
    std::filesystem::create_directories (folderOf (file), ec);
    if (ec)
        throw Error (file, "cannot make its folder " + folderOf (file) + ": " + ec.message());
}

} // namespace ictus::cli
