#pragma once
// The standalone run: parse the case, build the solver, loop to end_time with the writers on
// their schedules (frames, diagnostic probes, progress), write the summary. main() is a thin
// command line over runCase().
#include <string>

#include <memory>

#include "common/config/CaseFile.hpp"
#include "common/config/CaseSettings.hpp"
#include "common/config/Schema.hpp"
#include "fluid_sph/FluidOutput.hpp"
#include "fluid_sph/FluidParams.hpp"
#include "fluid_sph/Gauges.hpp"

namespace sphdem::fluid {

class FluidSolver;

struct RunOptions {
  std::string outDir;     // overrides [output] directory
  double endTime = -1.0;  // overrides [case] end_time when >= 0
};

struct RunResult {
  std::string runDir;
  long long steps = 0;
  std::size_t particles = 0;
  double maxDensityFluctuation = 0;
  double wallSeconds = 0;
};

/// The sections fluid_sph reads, parsed and validated.
struct FluidCase {
  config::CaseFile file;
  config::CaseSettings caseSettings;
  config::OutputSettings output;
  FluidParams fluid;
  GaugeParams gauges;  // [gauges], optional
};

/// Reads [case], [output], [fluid] and [gauges] of the case file at `path` and validates them. Throws
/// ConfigError.
FluidCase loadFluidCase(const std::string& path);

/// <dir>/fluid.h5 (+ .xmf) with the run's metadata, or null when [output] enabled = false.
std::unique_ptr<output::FrameWriter> openFrameWriter(const std::string& dir, const FluidCase& c,
                                                     const FluidSolver& solver);

/// Restart: <dir>/fluid.h5 continued after its first `keepFrames` frames, or null when
/// [output] enabled = false.
std::unique_ptr<output::FrameWriter> resumeFrameWriter(const std::string& dir, const FluidCase& c,
                                                       int keepFrames);

/// Runs the case file at `path`. Writes <run dir>/fluid.h5, fluid.xmf, summary.json and a copy
/// of the case. Throws ConfigError/IoError (user problems) and NumericalError.
RunResult runCase(const std::string& path, const RunOptions& options);

/// The Markdown reference of the sections fluid_sph reads.
std::string configReference();

}  // namespace sphdem::fluid
