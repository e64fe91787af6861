#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace ictus::cli
{

/** An option's check: a number above 0 ("--duration must be positive, got -1"). */
CLI::Validator positive();

/** An option's check: a number of 0 or more. */
CLI::Validator nonNegative();

/** An option's check: a number from `low` to `high`, both included ("must be from 1 to 1000, got 0"). */
CLI::Validator between (double low, double high);

/** An option's check: an even whole number from `low` to `high` (a video's size: H.264 needs even sizes). */
CLI::Validator evenBetween (int low, int high);

/** An option's check: a whole number from 0 to 2^64 - 1, as typed (no sign, no wrap-around, no exponent). */
CLI::Validator seedValue();

/** Whether two paths name one existing file (by another name, a link, "./" too). */
bool sameFile (const std::string& a, const std::string& b);

/** Refuses outputs that would replace an input (the same file by another name too): "OUT would overwrite the
    audio it is made from". */
void refuseOverwritingInput (const std::vector<std::string>& outputs, const std::string& input,
                             const std::string& what);

/** Checks, before any work, that the output folder can be written in, or made where it is not yet (tried, then
    taken away), or says why not: a file stands there, not writable, cannot be made. Leaves nothing behind. */
void checkOutputFolder (const std::string& folder);

/** The folder a file is written in ("." for a bare name). */
std::string folderOf (const std::string& file);

/** Makes the folder a file is to be written in, or says why it cannot be made. */
void makeFolderFor (const std::string& file);

} // namespace ictus::cli
