#pragma once
// Builds the participant options of one of our solvers from its case file: the endpoint from
// [coupling] and the run directory, the case hash from the file's text.
#include <string>

#include "Participant.hpp"
#include "common/config/CaseFile.hpp"
#include "common/config/CouplingSettings.hpp"

namespace sphdem::coupling {

/// Parses [coupling] of `file` and returns the options for `role`. Throws ConfigError.
ParticipantOptions participantOptions(const config::CaseFile& file, Role role,
                                      const std::string& name, const std::string& runDirectory,
                                      config::CouplingSettings* settingsOut = nullptr);

}  // namespace sphdem::coupling
