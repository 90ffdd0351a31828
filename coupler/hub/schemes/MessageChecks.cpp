#include "schemes/MessageChecks.hpp"

#include <cmath>

#include "Protocol.hpp"

namespace sphdem::coupling {

namespace {

// A message's time must be its window's: t_n = start + n * window_size, computed the same way by
// every participant, so only round-off may differ; a millionth of a window allows for a side
// that sums its steps. A state 1 s off was accepted silently before.
void checkTime(double time, double expected, const WindowClock& clock, const char* body,
               std::uint64_t n, const std::string& from) {
  if (!(std::abs(time - expected) <= 1e-6 * clock.windowSize))
    throw CouplingError("coupler: " + std::string(body) + " from the " + from + " for window " +
                        std::to_string(n) + " has time " + formatSeconds(time) +
                        " s, expected " + formatSeconds(expected) + " s (t_n = start_time + n * "
                        "window_size; proto/README.md §11)");
}

}  // namespace

void checkStateMessage(const Received& in, std::uint64_t n, const std::string& from,
                       const WindowClock& clock) {
  const auto& state = in.envelope.state();
  if (state.window() != n)
    throw CouplingError("coupler: InterfaceState from the " + std::string(roleName(Role::Solid)) +
                        " is for window " + std::to_string(state.window()) + ", expected " +
                        std::to_string(n));
  checkTime(state.time(), clock.time(state.window_end() ? n + 1 : n), clock, "InterfaceState", n,
            from);
  const InterfaceStateView v = in.stateView();
  validateShape(v, from);
  if (!in.bulk) validateValues(v, from);  // parsed by protobuf: not in the frame
}

void checkForcesMessage(const Received& out, std::uint64_t n, std::span<const std::int64_t> ids,
                        const std::string& from, const WindowClock& clock) {
  const auto& forces = out.envelope.forces();
  if (forces.window() != n)
    throw CouplingError("coupler: InterfaceForces from the " + std::string(roleName(Role::Fluid)) +
                        " is for window " + std::to_string(forces.window()) + ", expected " +
                        std::to_string(n));
  checkTime(forces.time(), clock.time(n), clock, "InterfaceForces", n, from);
  const InterfaceForcesView v = out.forcesView();
  validateShape(v, ids, from);
  if (!out.bulk) validateValues(v, from);  // parsed by protobuf: not in the frame
}

}  // namespace sphdem::coupling
