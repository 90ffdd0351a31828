#pragma once
// Parallel explicit: both sides compute window n at once. The hub passes the solid's state at
// t_n on to the fluid and at once answers the solid with the fluid's forces of window n-1, so
// neither waits for the other's window n:
//
//   solid --InterfaceState(n)--> hub --> fluid          fluid steps t_n -> t_n+1 on S_n
//                                hub --> solid          solid steps t_n -> t_n+1 on F_n-1,
//                                                       sent as InterfaceForces(n)
//   fluid --InterfaceForces(n)--> hub                   kept for window n+1 (and recorded)
//
// The first window (0, or the first after a restart) has no F_n-1: there the solid waits for
// F_n, as in the serial scheme. The sides see the serial scheme's messages in the serial
// scheme's order; only what the solid's forces are of changes, so a participant needs nothing
// new. The forces lag one window: first order in the window, like the explicit scheme's own
// error, and the window must be small for the same (added-mass) reasons.
//
// When the interface set changed between n-1 and n (fracture), the solid gets F_n-1 for the
// ids S_n has, by id, 0 for a new one.
#include <optional>

#include "InterfaceData.hpp"
#include "WindowRecord.hpp"
#include "schemes/CouplingScheme.hpp"

namespace sphdem::coupling {

struct Received;

class ParallelExplicit final : public CouplingScheme {
 public:
  explicit ParallelExplicit(SchemeContext context) : ctx_(context) {}
  std::string_view name() const override { return "parallel_explicit"; }
  void runWindow(std::uint64_t n) override;
  void expectAfterLastWindow(std::vector<Expected>& expected) override;
  void takeAfterLastWindow(std::vector<Received>& received) override;

 private:
  /// The fluid's forces of window m (that of `state_`): checked, recorded with the state, kept.
  void closeWindow(std::uint64_t m, Received& forces);

  SchemeContext ctx_;
  bool fluidOwesForces_ = false;        // the fluid computes window n-1's forces still
  std::optional<InterfaceForces> held_;  // F of the last closed window, for the solid
  WindowRecord open_;                    // the window whose forces are owed (state part)
  InterfaceState state_;                 // its state (ids always; arrays for a full record)
  double relaySeconds_ = 0;
};

}  // namespace sphdem::coupling
