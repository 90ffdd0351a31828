#pragma once
// fluid_sph --check: the case parsed and its particles built as a run would, nothing written.
#include <string>

#include "fluid_sph/FluidRun.hpp"

namespace sphdem::fluid {

// README, Benchmarks: the dam break at 20 k-1.3 M particles, one thread, 2-core AMD EPYC VM.
inline constexpr double kParticleStepsPerSecond = 5.5e6;
inline constexpr double kBytesPerParticle = 500;

/// Validates the case (with [coupling] when `coupled`), the run directory (without creating
/// it) and the endpoint, and returns what --check prints. Throws ConfigError / IoError.
std::string checkCase(const std::string& path, const RunOptions& options, bool coupled);

}  // namespace sphdem::fluid
