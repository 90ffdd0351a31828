#pragma once
// Builds the participant options of one of our solvers from its case file: the endpoint from
// [coupling] and the run directory, the case hash from the file's text.
#include <string>

#include "Participant.hpp"
#include "common/checkpoint/StateArchive.hpp"
#include "common/config/CaseFile.hpp"
#include "common/config/CouplingSettings.hpp"

namespace sphdem::coupling {

/// Parses [coupling] of `file` and returns the options for `role`. Throws ConfigError.
ParticipantOptions participantOptions(const config::CaseFile& file, Role role,
                                      const std::string& name, const std::string& runDirectory,
                                      config::CouplingSettings* settingsOut = nullptr);

/// Marks a checkpoint with the window and time it belongs to (entries checkpoint.window,
/// checkpoint.time), as the participant has them when the checkpoint is due.
void stampCheckpoint(checkpoint::StateArchive& a, const Participant& p);
/// On restart: throws IoError naming the file when the checkpoint is not of the window the
/// coupler restarts at (one window's file copied into another's directory).
void checkCheckpointWindow(const checkpoint::StateArchive& a, const Participant& p);

}  // namespace sphdem::coupling
