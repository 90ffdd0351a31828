#pragma once
// Which exit code (common/ExitCodes.hpp) an exception that reached main() stands for; one rule
// for fluid_sph, solid_dem and the coupler.
#include <exception>

#include "Protocol.hpp"
#include "common/Error.hpp"
#include "common/ExitCodes.hpp"

namespace sphdem {

inline int exitCodeFor(const std::exception& e) {
  if (dynamic_cast<const UserError*>(&e)) return kInputError;
  if (dynamic_cast<const coupling::EndpointError*>(&e)) return kInputError;  // fix: the case
  if (dynamic_cast<const coupling::CouplingError*>(&e)) return kPeerFailure;
  return kRunFailure;
}

}  // namespace sphdem
