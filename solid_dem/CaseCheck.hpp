#pragma once
// solid_dem --check: the case parsed and its discs and bonds built as a run would, nothing written.
#include <string>

#include "common/config/CaseFile.hpp"
#include "solid_dem/config/SolidConfig.hpp"

namespace sphdem::solid {

/// Validates the case (with [coupling] when `coupled`), the run directory (without creating
/// it) and the endpoint, and returns what --check prints. Throws ConfigError / IoError.
std::string checkCase(const SolidCase& c, const config::CaseFile& file, const std::string& outDir,
                      bool coupled);

}  // namespace sphdem::solid
