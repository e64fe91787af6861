#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

namespace ictus::test
{

/** The repository's root folder. */
std::string repoPath (const std::string& relative = {});

/** The authors' reference material (../shared/reference beside the repository), or empty when absent. */
std::string referencePath (const std::string& relative = {});

/** A fresh, empty temporary folder for one test, removed when the process exits. */
std::string tempDir (const std::string& name);

/** Runs f and expects it to throw ictus::Error with words in its message. */
void expectErrorMentioning (const std::function<void()>& f, const std::string& words);

/** A file's whole text (empty when it cannot be read). */
std::string fileText (const std::string& path);

/** Everything written to a file so far (a tmpfile() that code under test printed to), read from its start. */
std::string writtenTo (std::FILE* file);

} // namespace ictus::test

/** Skips the current test with a message when ../shared/reference is absent (a user's fresh clone). */
#define ICTUS_REQUIRE_REFERENCE()                                                              \
 do                                                                                            \
 {                                                                                             \
  if (ictus::test::referencePath().empty())                                                    \
   GTEST_SKIP() << "../shared/reference is absent: the authors' reference files are not here"; \
 } while (false)
