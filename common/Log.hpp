#pragma once
// Logging setup shared by the programs: a console logger named after the program, and
// optionally a file in the run directory.
#include <string>

namespace sphdem {

/// `level` is one of trace, debug, info, warn, error. Throws UserError on an unknown level.
void setupLogging(const std::string& program, const std::string& level,
                  const std::string& logFile = {});

}  // namespace sphdem
