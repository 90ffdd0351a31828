#include "schemes/SerialExplicit.hpp"

#include <chrono>

#include "CheckpointSchedule.hpp"
#include "HubLink.hpp"
#include "WindowRecord.hpp"
#include "schemes/MessageChecks.hpp"

namespace sphdem::coupling {
namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
}  // namespace

void SerialExplicit::runWindow(std::uint64_t n) {
  HubLink& link = ctx_.link;
  const RelayStamp stamp{ctx_.clock.isLast(n)};
  const std::string solid = link.label(Role::Solid), fluid = link.label(Role::Fluid);
  // 1. solid -> coupler: the interface state at t_n (after both sides' CheckpointDone, if due).
  std::vector<Expected> expected;
  ctx_.checkpoints.expect(n, expected);
  expected.push_back({Role::Solid, v1::Envelope::kState, "InterfaceState"});
  std::vector<Received> got = link.receive(expected);
  ctx_.checkpoints.commit(n, got, ctx_.recorder);
  Received& in = got.back();
  auto relayStart = Clock::now();
  WindowRecord w;
  w.window = n;
  w.time = ctx_.clock.time(n);
  w.solidCompute = in.envelope.state().compute_s();
  w.solidWait = in.envelope.state().wait_s();
  checkStateMessage(in, n, solid, ctx_.clock);
  // A frame passed on is gone: what is read from it comes first.
  const InterfaceStateView stateArrays = in.stateView();
  if (ctx_.recorder.wantsMessages()) state_ = in.toState();
  const auto stateIds = in.sharedIds();
  // 2. coupler -> fluid; the values in the frame are checked as they are relayed.
  if (!link.relay(in, Role::Fluid, stamp)) failValues(stateArrays, solid);
  double relay = secondsSince(relayStart);
  // 3. fluid -> coupler: window-averaged forces; the ids must be the state's.
  Received out = link.receive(Role::Fluid, v1::Envelope::kForces, "InterfaceForces");
  relayStart = Clock::now();
  w.fluidCompute = out.envelope.forces().compute_s();
  w.fluidWait = out.envelope.forces().wait_s();
  checkForcesMessage(out, n, *stateIds, fluid, ctx_.clock);
  const InterfaceForcesView forceArrays = out.forcesView();
  addForceBalance(w, forceArrays);
  if (ctx_.recorder.wantsMessages()) forces_ = out.toForces();
  // 4. coupler -> solid; the values checked as they are relayed.
  if (!link.relay(out, Role::Solid, stamp)) failValues(forceArrays, fluid);
  w.relaySeconds = relay + secondsSince(relayStart);
  ctx_.recorder.add(w, state_, forces_);
}

}  // namespace sphdem::coupling
