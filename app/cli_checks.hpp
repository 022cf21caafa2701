// What CLI11 reports badly, checked before it parses: no command, an unknown option before
// the command, and an option the command does not have (CLI11 would first bind the word after
// it to a positional and report that file missing: `repose run --bogus x` said "scene: File
// does not exist: x").
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace repose {

// Why argv does not address a command as `repose --help` lists them, in words that name the
// word at fault and where to look; "" when it does (or asks for --help or --version).
std::string cli_usage_problem(CLI::App& app, int argc, char** argv);

}  // namespace repose
