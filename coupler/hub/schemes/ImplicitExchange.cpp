#include "schemes/ImplicitExchange.hpp"

#include "CheckpointSchedule.hpp"
#include "HubLink.hpp"
#include "Messages.hpp"
#include "schemes/MessageChecks.hpp"

namespace sphdem::coupling {
namespace {

std::string ofIteration(const char* what, std::uint32_t k) {
  return std::string(what) + " of iteration " + std::to_string(k);
}

void expectIteration(std::uint32_t got, std::uint32_t k, const char* what, const std::string& from) {
  if (got != k)
    throw CouplingError("coupler: " + std::string(what) + " from the " + from + " is for iteration " +
                        std::to_string(got) + ", expected " + std::to_string(k));
}

void expectWindowEnd(const Received& r, bool end, const std::string& from) {
  if (r.envelope.state().window_end() != end)
    throw CouplingError("coupler: InterfaceState from the " + from + " is of the window's " +
                        (end ? "start" : "end") + ", expected its " + (end ? "end" : "start") +
                        " (window_end " + (end ? "true" : "false") + ")");
}

}  // namespace

BulkScalars ImplicitExchange::scalars(std::uint64_t n, std::uint32_t k) const {
  BulkScalars s;
  s.window = n;
  s.time = ctx_.clock.time(n);
  s.finalWindow = ctx_.clock.isLast(n);
  s.iteration = k;
  return s;
}

Received ImplicitExchange::receiveWindowStart(std::uint64_t n, WindowRecord& w) {
  std::vector<Expected> expected;
  ctx_.checkpoints.expect(n, expected);
  expected.push_back({Role::Solid, v1::Envelope::kState, "InterfaceState"});
  std::vector<Received> got = ctx_.link.receive(expected);
  ctx_.checkpoints.commit(n, got, ctx_.recorder);
  Received in = std::move(got.back());
  const std::string solid = ctx_.link.label(Role::Solid);
  checkStateMessage(in, n, solid, ctx_.clock);
  expectIteration(in.envelope.state().iteration(), 0, "InterfaceState", solid);
  expectWindowEnd(in, false, solid);
  w.solidCompute += in.envelope.state().compute_s();
  w.solidWait += in.envelope.state().wait_s();
  return in;
}

void ImplicitExchange::receiveStartAgain(const WindowInterface& iface, std::uint64_t n,
                                         std::uint32_t k, WindowRecord& w) {
  const std::string solid = ctx_.link.label(Role::Solid);
  Received again = ctx_.link.receive(Role::Solid, v1::Envelope::kState,
                                     ofIteration("InterfaceState", k));
  checkStateMessage(again, n, solid, ctx_.clock);
  expectIteration(again.envelope.state().iteration(), k, "InterfaceState", solid);
  expectWindowEnd(again, false, solid);
  iface.checkSameStart(again.stateView(), k, solid);
  w.solidCompute += again.envelope.state().compute_s();
  w.solidWait += again.envelope.state().wait_s();
}

ImplicitExchange::Answers ImplicitExchange::receiveAnswers(std::uint64_t, std::uint32_t k,
                                                           bool forces, bool end) {
  std::vector<Expected> expected;
  if (forces) expected.push_back({Role::Fluid, v1::Envelope::kForces, ofIteration("InterfaceForces", k)});
  if (end)
    expected.push_back({Role::Solid, v1::Envelope::kState,
                        ofIteration("InterfaceState of the window's end", k)});
  std::vector<Received> got = ctx_.link.receive(expected);
  Answers a;
  if (forces) a.forces = std::move(got.front());
  if (end) a.end = std::move(got.back());
  return a;
}

void ImplicitExchange::checkForces(const Received& out, const WindowInterface& iface,
                                   std::uint32_t k, WindowRecord& w) const {
  const std::string fluid = ctx_.link.label(Role::Fluid);
  checkForcesMessage(out, iface.start().window, iface.start().ids, fluid, ctx_.clock);
  expectIteration(out.envelope.forces().iteration(), k, "InterfaceForces", fluid);
  const InterfaceForcesView v = out.forcesView();
  if (out.bulk) validateValues(v, fluid);  // not relayed as it came: checked here
  w.fluidCompute += out.envelope.forces().compute_s();
  w.fluidWait += out.envelope.forces().wait_s();
  w.forceX = w.forceY = 0;
  addForceBalance(w, v);
}

void ImplicitExchange::takeEnd(const Received& end, const WindowInterface& iface,
                               std::uint32_t k, std::span<double> d, WindowRecord& w) const {
  const std::string solid = ctx_.link.label(Role::Solid);
  checkStateMessage(end, iface.start().window, solid, ctx_.clock);
  expectIteration(end.envelope.state().iteration(), k, "InterfaceState", solid);
  expectWindowEnd(end, true, solid);
  const InterfaceStateView v = end.stateView();
  if (end.bulk) validateValues(v, solid);
  iface.displacementOf(v, d, solid);
  w.solidCompute += end.envelope.state().compute_s();
  w.solidWait += end.envelope.state().wait_s();
}

void ImplicitExchange::sendFluidState(WindowInterface& iface, std::span<const double> d,
                                      std::uint32_t k) {
  const InterfaceStateView v = view(iface.fluidStateFor(d));
  if (!ctx_.link.sendState(scalars(iface.start().window, k), v, Role::Fluid))
    failValues(v, "coupler's iterate");
}

void ImplicitExchange::sendSolidForces(WindowInterface& iface, std::span<const double> f,
                                       std::uint32_t k) {
  const InterfaceForcesView v = view(iface.forcesFor(f));
  if (!ctx_.link.sendForces(scalars(iface.start().window, k), v, Role::Solid))
    failValues(v, "coupler's iterate");
}

void ImplicitExchange::accept(std::uint64_t n, std::uint32_t k, double displacementResidual,
                              double forceResidual, double busySeconds, WindowRecord& w,
                              const WindowInterface& iface, const InterfaceForces& forces) {
  sendVerdict(n, k, true);
  w.iterations = k + 1;
  w.displacementResidual = displacementResidual;
  w.forceResidual = forceResidual;
  w.relaySeconds = busySeconds;
  ctx_.recorder.add(w, iface.start(), forces);
}

void ImplicitExchange::sendVerdict(std::uint64_t n, std::uint32_t k, bool accepted) {
  for (Role r : ParticipantTable::kRoles) {
    v1::Envelope e;
    auto* v = e.mutable_iteration_verdict();
    v->set_window(n);
    v->set_iteration(k);
    v->set_accepted(accepted);
    ctx_.link.send(e, r);
  }
}

}  // namespace sphdem::coupling
