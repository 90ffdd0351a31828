#include "schemes/MessageChecks.hpp"

#include "Protocol.hpp"

namespace sphdem::coupling {

void checkStateMessage(const Received& in, std::uint64_t n, const std::string& from) {
  const auto& state = in.envelope.state();
  if (state.window() != n)
    throw CouplingError("coupler: InterfaceState from the " + std::string(roleName(Role::Solid)) +
                        " is for window " + std::to_string(state.window()) + ", expected " +
                        std::to_string(n));
  const InterfaceStateView v = in.stateView();
  validateShape(v, from);
  if (!in.bulk) validateValues(v, from);  // parsed by protobuf: not in the frame
}

void checkForcesMessage(const Received& out, std::uint64_t n, std::span<const std::int64_t> ids,
                        const std::string& from) {
  const auto& forces = out.envelope.forces();
  if (forces.window() != n)
    throw CouplingError("coupler: InterfaceForces from the " + std::string(roleName(Role::Fluid)) +
                        " is for window " + std::to_string(forces.window()) + ", expected " +
                        std::to_string(n));
  const InterfaceForcesView v = out.forcesView();
  validateShape(v, ids, from);
  if (!out.bulk) validateValues(v, from);  // parsed by protobuf: not in the frame
}

}  // namespace sphdem::coupling
