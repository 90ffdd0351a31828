#include "CaseParticipant.hpp"

#include <spdlog/spdlog.h>

namespace sphdem::coupling {

ParticipantOptions participantOptions(const config::CaseFile& file, Role role,
                                      const std::string& name, const std::string& runDirectory,
                                      config::CouplingSettings* settingsOut) {
  config::CouplingSettings settings;
  config::Schema schema("Coupling window and transport");
  config::declare(schema, settings);
  file.parse("coupling", schema);
  ParticipantOptions o;
  o.name = name;
  o.role = role;
  o.endpoint = config::resolveEndpoint(settings, runDirectory);
  o.caseHash = config::hashText(file.text());
  o.timeoutSeconds = settings.timeout;
  o.connectTimeoutSeconds = settings.connectTimeout;
  o.program = name;
  o.onWaiting = [](const std::string& what) { spdlog::info("{}", what); };
  if (settingsOut) *settingsOut = settings;
  return o;
}

}  // namespace sphdem::coupling
