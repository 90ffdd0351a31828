// solid_dem: the bonded DEM solid, standalone. Thin over solid_dem_lib.
//   solid_dem CASE.toml [--out DIR] [--threads N] [--log-level info] [--coupled]
//   solid_dem --config-reference | --output-reference
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <iostream>

#include "common/CommandLine.hpp"
#include "common/Error.hpp"
#include "common/ExitCodes.hpp"
#include "coupler/adapter/ExitCodeFor.hpp"
#include "common/Log.hpp"
#include "common/config/CaseFile.hpp"
#include "common/output/DiskSpace.hpp"
#include "solid_dem/CaseCheck.hpp"
#include "solid_dem/config/SolidConfig.hpp"
#include "solid_dem/coupled/CoupledRun.hpp"
#include "solid_dem/output/SolidOutputSpec.hpp"
#include "solid_dem/solver/StandaloneRun.hpp"

int main(int argc, char** argv) {
  sphdem::output::disableHdf5ExitCleanup();  // common/output/DiskSpace.hpp: no crash after a full disk
  CLI::App app{"solid_dem: bonded DEM solid (Wu, Yang & Wright §2)"};
  std::string casePath, outDir, level = "info";
  int threads = 0;
  bool reference = false, outputReference = false, coupled = false, check = false;
  app.add_option("case", casePath, "Case file (TOML)");
  app.add_option("--out", outDir, "Run directory (overrides [output] directory)");
  app.add_option("--threads", threads, "OpenMP threads (0: default)")->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", level, "trace, debug, info, warn, error");
  app.add_flag("--config-reference", reference, "Print the Markdown reference of the case keys");
  app.add_flag("--output-reference", outputReference,
               "Print the Markdown reference of every output field (solid.h5)");
  app.add_flag("--coupled", coupled,
               "Run as the solid participant of a coupled run ([coupling] names the coupler)");
  app.add_flag("--check", check,
               "Check the case (with --coupled: its [coupling] too) and the run directory, print "
               "the disc count and an estimate of memory and run time, and exit; writes nothing");
  if (auto rc = sphdem::parseCommandLine(app, argc, argv, "solid_dem")) return *rc;
  if (reference) {
    std::cout << sphdem::solid::configReference();
    return 0;
  }
  if (outputReference) {
    std::cout << sphdem::solid::outputReference();
    return 0;
  }
  try {
    sphdem::setupLogging("solid_dem", level);
    if (casePath.empty()) throw sphdem::UserError("solid_dem: no case file given (see --help)");
    sphdem::config::CaseFile file(casePath);
    const auto c = sphdem::solid::loadSolidCase(file);
    if (check) {
      std::cout << sphdem::solid::checkCase(c, file, outDir, coupled);
      return sphdem::kSuccess;
    }
    if (coupled)
      sphdem::solid::runCoupled(c, file, {outDir, threads});
    else
      sphdem::solid::runStandalone(c, {outDir, threads});
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return sphdem::exitCodeFor(e);
  }
  return sphdem::kSuccess;
}
