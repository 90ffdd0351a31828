#include "CaseParticipant.hpp"

#include <spdlog/spdlog.h>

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

}  // namespace sphdem::coupling
