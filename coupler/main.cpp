// coupler: the hub process of a coupled run. Thin over coupler_lib.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "Coupler.hpp"
#include "common/Error.hpp"
#include "common/Log.hpp"
#include "common/Progress.hpp"
#include "common/config/CaseFile.hpp"
#include "common/config/CaseSettings.hpp"
#include "common/config/CouplingSettings.hpp"

using namespace sphdem;

int main(int argc, char** argv) {
  CLI::App app{"coupler: joins fluid_sph and solid_dem (or any program speaking proto/) over "
               "ZeroMQ, one coupling window at a time"};
  std::string casePath, outDir, logLevel = "info";
  bool reference = false;
  app.add_option("case", casePath, "Case file (TOML) with [case], [coupling], [output]");
  app.add_option("--out", outDir, "Run directory (overrides [output] directory)");
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error");
  app.add_flag("--config-reference", reference, "Print the Markdown reference of the keys");
  CLI11_PARSE(app, argc, argv);

  config::CaseSettings caseSettings;
  config::CouplingSettings coupling;
  config::OutputSettings output;
  config::Schema caseSchema("The case: name, duration, gravity");
  config::Schema couplingSchema("Coupling window and transport");
  config::Schema outputSchema("Where and how often results are written");
  config::declare(caseSchema, caseSettings);
  config::declare(couplingSchema, coupling);
  config::declare(outputSchema, output);
  if (reference) {
    std::printf("%s%s%s", caseSchema.markdown("case").c_str(),
                couplingSchema.markdown("coupling").c_str(), outputSchema.markdown("output").c_str());
    return 0;
  }
  try {
    setupLogging("coupler", logLevel);
    if (casePath.empty()) throw UserError("coupler: a case file is required (coupler CASE.toml)");
    config::CaseFile file(casePath);
    file.parse("case", caseSchema);
    file.parse("coupling", couplingSchema);
    file.parse("output", outputSchema, false);
    std::string runDir = config::prepareRunDirectory(output, caseSettings, outDir);
    setupLogging("coupler", logLevel, runDir + "/coupler.log");

    coupling::CouplerOptions o;
    o.endpoint = config::resolveEndpoint(coupling, runDir);
    o.caseHash = config::hashText(file.text());
    o.windowSize = coupling.window;
    o.endTime = caseSettings.endTime;
    o.timeoutSeconds = coupling.timeout;
    o.heartbeatSeconds = coupling.heartbeatInterval;
    o.connectTimeoutSeconds = coupling.connectTimeout;
    if (!(coupling.heartbeatInterval < coupling.timeout))
      throw ConfigError(casePath + ": [coupling] heartbeat_interval = " +
                        std::to_string(coupling.heartbeatInterval) + " must be less than timeout = " +
                        std::to_string(coupling.timeout) + ", or a live peer would be taken for dead");
    o.recordPath = runDir + "/coupling.h5";
    o.recordMessages = coupling.recordMessages;
    coupling::Coupler coupler(o);
    Progress progress("coupler", caseSettings.endTime);
    coupler.onWindow([&](const coupling::WindowRecord& w) {
      progress.update(w.time + coupling.window, static_cast<long long>(w.window + 1));
    });
    coupler.run();
    spdlog::info("coupled run finished: {} windows, largest third-law residual {:.3e} N; record "
                 "in {}", coupler.windows(), coupler.largestResidual(), o.recordPath);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}
