#pragma once
// [coupling]: the window schedule and the transport, read by the coupler and by both solvers
// when they run coupled.
#include <cstdint>
#include <string>

#include "common/config/Schema.hpp"

namespace sphdem::config {

struct CouplingSettings {
  double window = 1e-4;              // s
  std::string scheme = "serial_explicit";
  std::string endpoint = "ipc";      // "ipc" = ipc://<run dir>/coupler.ipc, or a full ZeroMQ URL
  double timeout = 4.0;              // s, a peer silent this long is dead (all stop within 5 s)
  double heartbeatInterval = 0.5;    // s, "alive" messages while computing or waiting
  double connectTimeout = 60.0;      // s, deadline of the handshake (start-up)
  bool recordMessages = false;       // keep every message for replay
  double checkpointInterval = 0;     // s of simulated time between checkpoints; 0 = none
  std::string fluidProgram = "fluid_sph";  // what the launch script starts as the fluid
  std::string solidProgram = "solid_dem";  // ... and as the solid
};

void declare(Schema& s, CouplingSettings& c);

/// The ZeroMQ endpoint: "ipc" becomes ipc://<runDirectory>/coupler.ipc.
std::string resolveEndpoint(const CouplingSettings& c, const std::string& runDirectory);

/// Windows between checkpoints: checkpoint_interval / window rounded, at least 1; 0 if off.
std::uint64_t checkpointEveryWindows(const CouplingSettings& c);

}  // namespace sphdem::config
