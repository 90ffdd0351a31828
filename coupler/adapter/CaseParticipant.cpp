#include "CaseParticipant.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "common/Error.hpp"
#include "common/config/CaseSettings.hpp"

namespace sphdem::coupling {

ParticipantOptions participantOptions(const config::CaseFile& file, Role role,
                                      const std::string& name, const std::string& runDirectory,
                                      config::CouplingSettings* settingsOut) {
  config::CouplingSettings settings;
  config::Schema schema("Coupling window and transport");
  config::declare(schema, settings);
  file.parse("coupling", schema);
  config::CaseSettings run;  // for end_time: the same rules as the coupler's, checked here too
  config::Schema caseSchema;
  config::declare(caseSchema, run);
  file.parse("case", caseSchema);
  config::validate(settings, run.endTime, file.path());
  ParticipantOptions o;
  o.name = name;
  o.role = role;
  o.endpoint = config::resolveEndpoint(settings, runDirectory);
  o.caseHash = config::hashText(file.text());
  o.timeoutSeconds = settings.timeout;
  o.connectTimeoutSeconds = settings.connectTimeout;
  o.computeTimeoutSeconds = settings.computeTimeout;
  o.program = name;
  o.onWaiting = [](const std::string& what) { spdlog::info("{}", what); };
  if (settingsOut) *settingsOut = settings;
  return o;
}

void stampCheckpoint(checkpoint::StateArchive& a, const Participant& p) {
  a.put("checkpoint.window", static_cast<long long>(p.window()));
  a.put("checkpoint.time", p.time());
}

void checkCheckpointWindow(const checkpoint::StateArchive& a, const Participant& p) {
  const long long window = a.getInteger("checkpoint.window");
  const double time = a.getDouble("checkpoint.time");
  if (window != static_cast<long long>(p.window()) ||
      std::abs(time - p.time()) > 1e-9 * std::max(1.0, std::abs(p.time())))
    throw IoError(a.source() + ": is the checkpoint of window " + std::to_string(window) +
                  " (t = " + std::to_string(time) + " s), but the coupler restarts at window " +
                  std::to_string(p.window()) + " (t = " + std::to_string(p.time()) +
                  " s): a file copied from another checkpoint?");
}

}  // namespace sphdem::coupling
