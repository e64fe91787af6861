#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace ictus::cli
{

/** An option's check: a number above 0 ("--duration must be positive, got -1"). */
CLI::Validator positive();

/** An option's check: a number of 0 or more. */
CLI::Validator nonNegative();

/** An option's check: a number from `low` to `high`, both included ("must be from 1 to 1000, got 0"). */
CLI::Validator between (double low, double high);

} // namespace ictus::cli
