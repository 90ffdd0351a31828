#pragma once
// The standalone loop of solid_dem (no coupling): step at the stable Δt until [case] end_time,
// equilibrium or the first bond break; frames on a PeriodicSchedule; result.json at the end.
#include <string>

#include "solid_dem/config/SolidConfig.hpp"
#include "solid_dem/output/SolidWriter.hpp"

namespace sphdem::solid {

struct RunOptions {
  std::string outDir;  ///< overrides [output] directory
  int threads = 0;     ///< 0: OpenMP default
};

/// Runs `c` to its end; writes <run dir>/solid.h5, solid.xmf (if [output] enabled) and
/// result.json. Throws NumericalError if the state becomes non-finite.
RunSummary runStandalone(const SolidCase& c, const RunOptions& options);

}  // namespace sphdem::solid
