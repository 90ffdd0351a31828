#pragma once
// Command-line parsing shared by the programs: --version, and a bad command line exits with
// kInputError (CLI11's own codes are >= 100 and say nothing the table in the README names).
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "common/ExitCodes.hpp"
#include "common/Version.hpp"

namespace sphdem {

/// Adds --version ("PROGRAM 0.1.0 (git <commit>)") and parses. Returns the exit code when the
/// program must stop now: 0 after --help or --version, kInputError after a message naming what
/// was wrong with the command line; nullopt when it should go on.
inline std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv,
                                           const std::string& program) {
  app.set_version_flag("--version", versionLine(program), "Print the version and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int cliCode = app.exit(e);  // prints help, version or the error
    return cliCode == 0 ? kSuccess : kInputError;
  }
  return std::nullopt;
}

}  // namespace sphdem
