#pragma once

#include <string>

namespace ictus::test
{

/** What a run of the `ictus` executable printed and returned. */
struct CommandResult
{
    int exitCode = -1;
    std::string out, err;
};

/** Runs `ictus <arguments>` (a shell-quoted argument string), capturing stdout and stderr. */
CommandResult runIctus (const std::string& arguments);

/** Runs `<environment> ictus <arguments>`, the environment's NAME=value words set for this run only. */
CommandResult runIctusWith (const std::string& environment, const std::string& arguments);

/** Expects a failed run that printed one line, "error: ..." mentioning `mention`, and exited non-zero. */
void expectCleanError (const CommandResult& r, const std::string& mention);

/** Writes a small dataset in ConductorMotion100 layout: clips of `seconds` whose motion follows a beat in the mel;
    with `truth`, each folder has a truth.json with those beats, four to the bar. */
void writeTinyDataset (const std::string& root, int train, int val, int test, int seconds, bool truth = false);

/** Writes a mono 16-bit WAV file of a click track. */
void writeClickWav (const std::string& path, double seconds, double bpm, int sampleRate = 22050);

} // namespace ictus::test
