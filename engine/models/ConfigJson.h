#pragma once

// Reading numbers of a model's JSON configuration safely: nlohmann's own conversion of a float too large for an int
// is undefined behaviour (found by tests/fuzz, ModelConfigFuzzer), and a wrong type throws its own exception type.

#include "core/Error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace ictus
{

/** The integer at key (fallback when absent); a non-number, a fraction or a value outside int is an ictus::Error. */
inline int configInt (const nlohmann::json& json, const char* key, int fallback, const std::string& what)
{
    if (! json.is_object() || ! json.contains (key))
        return fallback;
    const auto& v = json[key];
    const double x = v.is_number() ? v.get<double>() : std::nan ("");
    if (! std::isfinite (x) || x != std::floor (x) || x < double (std::numeric_limits<int>::min()) || x > double (std::numeric_limits<int>::max()))
        throw Error (what + ": " + key + " must be a whole number, got " + v.dump());
    return v.is_number_float() ? int (x) : v.get<int>();
}

} // namespace ictus
