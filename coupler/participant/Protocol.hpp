#pragma once
// Protocol constants and the error types of the participant library. The library depends on
// the generated protobuf code and ZeroMQ only, so another code can link it without our solvers.
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace sphdem::coupling {

/// Bumped on any change of message meaning; a peer with another version is refused (see
/// proto/README.md, "Versioning").
inline constexpr std::uint32_t kProtocolVersion = 1;

enum class Role { Fluid, Solid };
inline const char* roleName(Role r) { return r == Role::Fluid ? "fluid" : "solid"; }

/// A participant's ZeroMQ routing id: its role, alone ("solid") or with a suffix after a dot
/// ("solid.3f9a..."). Our participants add a random suffix, so a second solid started on a live
/// run is a connection of its own, which the coupler sees and refuses with a message; with
/// equal routing ids ZeroMQ would drop it silently (proto/README.md §1).
inline bool routingIdIsFor(const std::string& id, Role r) {
  const std::string role = roleName(r);
  return id == role || (id.size() > role.size() + 1 && id.compare(0, role.size(), role) == 0 &&
                        id[role.size()] == '.');
}

/// "0.5", "60": seconds for messages.
inline std::string formatSeconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

/// A coupling failure: a peer's invalid message, a refused handshake, a misuse of the lifecycle.
class CouplingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The case's endpoint cannot be used: bind or connect refused (a socket path too long, a port
/// in use, a file there that is not a socket). The fix is in the case or the command line, so
/// the programs exit with the input-error code for it (README, exit codes).
class EndpointError : public CouplingError {
 public:
  using CouplingError::CouplingError;
};

/// A peer that did not answer within the deadline (dead or hung), or that told us to stop.
class PeerError : public CouplingError {
 public:
  using CouplingError::CouplingError;
};

}  // namespace sphdem::coupling
