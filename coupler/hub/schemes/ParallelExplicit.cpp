#include "schemes/ParallelExplicit.hpp"

#include <chrono>
#include <unordered_map>

#include "CheckpointSchedule.hpp"
#include "HubLink.hpp"
#include "schemes/MessageChecks.hpp"

namespace sphdem::coupling {
namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// `f` for the ids `ids`: itself when they are its ids, else by id, 0 for an id it lacks.
InterfaceForces forIds(const InterfaceForces& f, const std::vector<std::int64_t>& ids) {
  if (f.ids == ids) return f;
  std::unordered_map<std::int64_t, std::size_t> at;
  for (std::size_t k = 0; k < f.ids.size(); ++k) at.emplace(f.ids[k], k);
  InterfaceForces out;
  out.ids = ids;
  out.fx.assign(ids.size(), 0.0);
  out.fy.assign(ids.size(), 0.0);
  for (std::size_t k = 0; k < ids.size(); ++k)
    if (auto it = at.find(ids[k]); it != at.end()) {
      out.fx[k] = f.fx[it->second];
      out.fy[k] = f.fy[it->second];
    }
  out.reactionX = f.reactionX;
  out.reactionY = f.reactionY;
  return out;
}
}  // namespace

void ParallelExplicit::closeWindow(std::uint64_t m, Received& out) {
  const auto start = Clock::now();
  const auto& forces = out.envelope.forces();
  open_.fluidCompute = forces.compute_s();
  open_.fluidWait = forces.wait_s();
  checkForcesMessage(out, m, state_.ids, ctx_.link.label(Role::Fluid), ctx_.clock);
  const InterfaceForcesView v = out.forcesView();
  addForceBalance(open_, v);
  InterfaceForces f;
  f.window = m;
  if (!out.copyTo(f)) failValues(v, ctx_.link.label(Role::Fluid));
  held_ = std::move(f);
  open_.relaySeconds = relaySeconds_ + secondsSince(start);
  ctx_.recorder.add(open_, state_, *held_);
  fluidOwesForces_ = false;
}

void ParallelExplicit::runWindow(std::uint64_t n) {
  HubLink& link = ctx_.link;
  const RelayStamp stamp{ctx_.clock.isLast(n)};
  const std::string solid = link.label(Role::Solid);
  // 1. What the fluid owes of window n-1, each side's CheckpointDone (if due), the solid's S_n.
  std::vector<Expected> expected;
  if (fluidOwesForces_)
    expected.push_back({Role::Fluid, v1::Envelope::kForces,
                        "InterfaceForces of window " + std::to_string(n - 1)});
  ctx_.checkpoints.expect(n, expected);
  expected.push_back({Role::Solid, v1::Envelope::kState, "InterfaceState"});
  std::vector<Received> got = link.receive(expected);
  if (fluidOwesForces_) closeWindow(n - 1, got.front());
  ctx_.checkpoints.commit(n, got, ctx_.recorder);  // the record holds window n-1 now
  Received& in = got.back();
  const auto start = Clock::now();
  open_ = WindowRecord{};
  open_.window = n;
  open_.time = ctx_.clock.time(n);
  open_.solidCompute = in.envelope.state().compute_s();
  open_.solidWait = in.envelope.state().wait_s();
  checkStateMessage(in, n, solid, ctx_.clock);
  const InterfaceStateView stateArrays = in.stateView();
  if (ctx_.recorder.wantsMessages())
    state_ = in.toState();
  else
    state_.ids.assign(stateArrays.ids.begin(), stateArrays.ids.end());
  state_.window = n;
  // 2. S_n to the fluid, which starts window n.
  if (!link.relay(in, Role::Fluid, stamp)) failValues(stateArrays, solid);
  relaySeconds_ = secondsSince(start);
  // 3. The solid's forces: F_n-1 at once, or in the first window F_n once the fluid has it.
  if (!held_) {
    Received out = link.receive(Role::Fluid, v1::Envelope::kForces, "InterfaceForces");
    closeWindow(n, out);
  } else {
    fluidOwesForces_ = true;
  }
  const auto sendStart = Clock::now();
  const InterfaceForces forces = forIds(*held_, state_.ids);
  BulkScalars s;
  s.window = n;
  s.time = ctx_.clock.time(n);
  s.finalWindow = stamp.finalWindow;
  s.reactionX = forces.reactionX;
  s.reactionY = forces.reactionY;
  if (!link.sendForces(s, view(forces), Role::Solid))
    failValues(view(forces), "coupler");  // checked when it came: cannot fail here
  relaySeconds_ += secondsSince(sendStart);
}

void ParallelExplicit::expectAfterLastWindow(std::vector<Expected>& expected) {
  if (fluidOwesForces_)
    expected.push_back({Role::Fluid, v1::Envelope::kForces,
                        "InterfaceForces of window " + std::to_string(open_.window)});
}

void ParallelExplicit::takeAfterLastWindow(std::vector<Received>& received) {
  if (fluidOwesForces_) closeWindow(open_.window, received.front());
}

}  // namespace sphdem::coupling
