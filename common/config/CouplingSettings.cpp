#include "common/config/CouplingSettings.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace sphdem::config {

void declare(Schema& s, CouplingSettings& c) {
  s.real("window", c.window).unit("s").positive().doc(
      "Coupling window: interface data is exchanged once per window; each side subcycles inside");
  s.choice("scheme", c.scheme, {"serial_explicit", "parallel_explicit"}).doc(
      "Coupling scheme: serial_explicit = solid state, then fluid step and forces, then solid "
      "step; parallel_explicit = both sides step window n at once, the fluid on the solid's "
      "state at t_n, the solid on the fluid's forces of window n-1 (proto/README.md §3)");
  s.string("endpoint", c.endpoint).doc(
      "\"ipc\" (a socket file coupler.ipc in the run directory) or a ZeroMQ URL such as "
      "\"tcp://0.0.0.0:5555\" (coupler) / \"tcp://host:5555\" (solvers)");
  s.real("timeout", c.timeout).unit("s").positive().doc(
      "A peer silent for this long (no data, no heartbeat) is reported dead and the run stops");
  s.real("heartbeat_interval", c.heartbeatInterval).unit("s").positive().doc(
      "Interval of the heartbeats each side sends while it computes or waits (< timeout)");
  s.real("connect_timeout", c.connectTimeout).unit("s").positive().doc(
      "Deadline for both participants to connect and say Hello at start-up");
  s.real("checkpoint_interval", c.checkpointInterval).unit("s").min(0).doc(
      "Simulated time between checkpoints of the whole stack, rounded to whole windows; 0 = "
      "none. scripts/run_coupled.sh --restart continues from the latest");
  s.boolean("record_messages", c.recordMessages).doc(
      "Record every interface message in coupling.h5 (for replay)");
  // Only scripts/run_coupled.sh reads these two; it checks them before starting anything.
  s.string("fluid_program", c.fluidProgram)
      .doc("What scripts/run_coupled.sh starts as the fluid participant: fluid_sph, or any "
           "command line (words split as a shell does; {case}, {out}, {threads} and {endpoint} "
           "replaced by the case file, run directory, thread count and coupler endpoint)");
  s.string("solid_program", c.solidProgram)
      .doc("What scripts/run_coupled.sh starts as the solid participant: solid_dem, lammps "
           "(solid_lammps/lammps_solid.py), or any command line, as fluid_program");
}

std::string resolveEndpoint(const CouplingSettings& c, const std::string& runDirectory) {
  if (c.endpoint != "ipc") return c.endpoint;
  return "ipc://" + std::filesystem::absolute(runDirectory + "/coupler.ipc").string();
}

std::uint64_t checkpointEveryWindows(const CouplingSettings& c) {
  if (!(c.checkpointInterval > 0)) return 0;
  return static_cast<std::uint64_t>(std::max(1.0, std::round(c.checkpointInterval / c.window)));
}

}  // namespace sphdem::config
