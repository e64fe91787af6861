#pragma once

#include <string>

namespace ictus
{

/** A number as a person writes it in a message: at most `decimals` decimals, no trailing zeros ("99999", "4.3"). */
std::string formatNumber (double value, int decimals = 3);

} // namespace ictus
