#pragma once

#include "TestSupport.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/stat.h>

namespace ictus::test
{

/** True when a file or folder exists. */
inline bool exists (const std::string& path)
{
    struct stat info;
    return ::stat (path.c_str(), &info) == 0;
}

/** The number of entries in a folder (to check that nothing, not even a temporary file, was left behind). */
int entriesIn (const std::string& folder);

/** The file's size in bytes (-1 when missing). */
long long fileSize (const std::string& path);

/** Runs the Khronos glTF-Validator on a file; returns its exit code (0: no errors, no warnings) and its output. */
int runGltfValidator (const std::string& file, std::string& output);

/** True when node and scripts/npm/node_modules/gltf-validator are installed (scripts/setup.sh installs them). */
bool gltfValidatorAvailable();

} // namespace ictus::test
