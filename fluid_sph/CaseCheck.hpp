#pragma once
// fluid_sph --check: the case parsed and its particles built as a run would, nothing written.
#include <string>

#include "fluid_sph/FluidRun.hpp"

namespace sphdem::fluid {

/// Validates the case (with [coupling] when `coupled`), the run directory (without creating
/// it) and the endpoint, and returns what --check prints. Throws ConfigError / IoError.
std::string checkCase(const std::string& path, const RunOptions& options, bool coupled);

}  // namespace sphdem::fluid
