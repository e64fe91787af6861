#pragma once

// Reading whole numbers from outside JSON (model configurations, checkpoint headers, training state) safely:
// nlohmann's own conversion of a float outside the target type (1.8e25 to int, -39.98 to uint64) is undefined
// behaviour (found by tests/fuzz, ModelConfigFuzzer, twice), and a wrong type throws its own exception type.

#include "ictus/Error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>

namespace ictus
{

/** The JSON value as a whole number of type T; a non-number, a fraction or a value outside T is an ictus::Error. */
template<typename T>
T wholeNumber (const nlohmann::json& v, const std::string& what)
{
    static_assert (std::is_integral_v<T> && ! std::is_same_v<T, bool>);
    using Limits = std::numeric_limits<T>;
    const auto refuse = [&]
    {
        return Error (what + " must be a whole number from " + std::to_string (Limits::min()) + " to "
                      + std::to_string (Limits::max()) + ", got " + v.dump());
    };
    if (v.is_number_unsigned())
    {
        const auto u = v.get<std::uint64_t>();
        if (u > std::uint64_t (Limits::max()))
            throw refuse();
        return T (u);
    }
    if (v.is_number_integer())
    {
        const auto i = v.get<std::int64_t>();
        if ((std::is_signed_v<T> && i < std::int64_t (Limits::min())) || (std::is_unsigned_v<T> && i < 0)
            || (i > 0 && std::uint64_t (i) > std::uint64_t (Limits::max())))
            throw refuse();
        return T (i);
    }
    const double x = v.is_number_float() ? v.get<double>() : std::nan ("");
    // Limits::max() + 1 is a power of two, exact as a double: below it, every whole double converts exactly.
    const double end = std::ldexp (1.0, Limits::digits);
    if (! std::isfinite (x) || x != std::floor (x) || x < double (Limits::min()) || x >= end)
        throw refuse();
    return T (x);
}

/** The whole number at key (fallback when absent or when json is not an object); see wholeNumber. */
template<typename T>
T configWhole (const nlohmann::json& json, const char* key, T fallback, const std::string& what)
{
    if (! json.is_object() || ! json.contains (key))
        return fallback;
    return wholeNumber<T> (json[key], what + ": " + key);
}

/** The int at key (fallback when absent); a non-number, a fraction or a value outside int is an ictus::Error. */
inline int configInt (const nlohmann::json& json, const char* key, int fallback, const std::string& what)
{
    return configWhole<int> (json, key, fallback, what);
}

} // namespace ictus
