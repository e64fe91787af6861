#pragma once

#include <CLI/CLI.hpp>

namespace ictus::cli
{

// One add<Name>Command (CLI::App&) per subcommand, each in commands/<Name>Command.cpp.

} // namespace ictus::cli
