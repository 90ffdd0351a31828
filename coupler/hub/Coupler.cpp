#include "Coupler.hpp"

#include <chrono>
#include <cmath>
#include <spdlog/spdlog.h>

#include "Channel.hpp"
#include "Checkpoints.hpp"
#include "ExchangeRecord.hpp"
#include "Messages.hpp"
#include "Protocol.hpp"

namespace sphdem::coupling {
namespace {

using Clock = std::chrono::steady_clock;

std::string roleOf(v1::Role r) {
  return r == v1::ROLE_FLUID ? "fluid" : r == v1::ROLE_SOLID ? "solid" : "unspecified";
}

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(std::llround(seconds * 1000.0)));
}

/// What every receive after the handshake refuses: another protocol version, and an Error
/// (the sender failed).
void refuseVersionOrError(const Received& r) {
  const auto& e = r.envelope;
  if (e.protocol_version() != kProtocolVersion)
    throw CouplingError("coupler: the " + printableId(r.from) + " sent protocol version " +
                        std::to_string(e.protocol_version()) + ", expected " +
                        std::to_string(kProtocolVersion));
  if (e.body_case() == v1::Envelope::kError)
    throw PeerError("coupler: the " + printableId(r.from) + " (" + e.error().participant() +
                    ") failed: " + e.error().reason());
}

}  // namespace

std::uint64_t windowCount(double start, double end, double window) {
  double n = (end - start) / window;
  double rounded = std::round(n);
  if (std::abs(n - rounded) < 1e-9 * std::max(1.0, rounded)) return static_cast<std::uint64_t>(rounded);
  return static_cast<std::uint64_t>(std::ceil(n));
}

Coupler::Coupler(CouplerOptions options) : options_(std::move(options)) {
  if (!(options_.windowSize > 0) || !(options_.endTime > options_.startTime))
    throw CouplingError("coupler: window size must be > 0 and end time after start time");
  windows_ = windowCount(options_.startTime, options_.endTime, options_.windowSize);
}

Coupler::~Coupler() = default;

void Coupler::stopAll(const std::string& reason) noexcept {
  if (!channel_) return;
  for (const char* peer : {"fluid", "solid"}) {
    try {
      v1::Envelope e;
      e.mutable_stop()->set_reason(reason);
      channel_->send(e, peer);
    } catch (...) {
      // The peer is gone already; nothing to tell it.
    }
  }
}

Received Coupler::receiveFrom(const std::string& from, int expected, const char* what,
                              bool heartbeatOther) {
  const auto timeout = millis(options_.timeoutSeconds);
  const auto slice = std::max(millis(options_.heartbeatSeconds), std::chrono::milliseconds(1));
  auto deadline = Clock::now() + timeout;
  if (from == "solid" && pendingSolid_) {  // sent ahead while we waited for the fluid
    Received r = std::move(*pendingSolid_);
    pendingSolid_.reset();
    if (static_cast<int>(r.envelope.body_case()) != expected)
      throw CouplingError("coupler: expected " + std::string(what) + " from the solid, got " +
                          bodyName(r.envelope) + " (messages out of order)");
    return r;
  }
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0)
      throw PeerError("coupler: no " + std::string(what) + " from the " + from + " (" +
                      (from == "fluid" ? fluidName_ : solidName_) + ") and no heartbeat within " +
                      formatSeconds(options_.timeoutSeconds) + " s: it is dead or hung");
    // Wait in heartbeat slices; after each, tell both sides the coupler is alive: the one that
    // waits for us, and the one we wait for, which looks for them (and for a Stop) once per
    // heartbeat interval while it computes, so a dead coupler stops it within the timeout.
    // A send that fails means that side's connection is gone.
    auto r = channel_->receive(std::min(left, slice));
    if (heartbeatOther && channel_->secondsSinceSend() >= options_.heartbeatSeconds) {
      sendHeartbeat(from == "fluid" ? "solid" : "fluid");
      sendHeartbeat(from);
    }
    if (!r) continue;
    auto& e = r->envelope;
    refuseVersionOrError(*r);
    if (e.body_case() == v1::Envelope::kHeartbeat) {
      if (r->from == from) deadline = Clock::now() + timeout;
      continue;
    }
    if (r->from != from)
      throw CouplingError("coupler: unexpected " + bodyName(e) + " from the " + printableId(r->from) +
                          " while waiting for " + what + " from the " + from);
    if (static_cast<int>(e.body_case()) != expected)
      throw CouplingError("coupler: expected " + std::string(what) + " from the " + from +
                          ", got " + bodyName(e) + " (messages out of order)");
    return std::move(*r);
  }
}

void Coupler::sendHeartbeat(const std::string& peer) {
  v1::Envelope e;
  e.mutable_heartbeat()->set_time(0.0);
  try {
    // A full queue means the peer is alive but busy (it reads once per heartbeat interval
    // while it computes): this heartbeat is skipped, not taken for a death.
    if (!channel_->send(e, peer, /*dontWait=*/true))
      spdlog::debug("heartbeat to the {} skipped: its queue is full", peer);
  } catch (const PeerError&) {
    throw PeerError("coupler: lost the connection to the " + peer + " (" +
                    (peer == "fluid" ? fluidName_ : solidName_) + "): it exited or was killed");
  }
}

void Coupler::handshake() {
  bool seenFluid = false, seenSolid = false;
  const auto timeout = millis(options_.connectTimeoutSeconds);
  auto deadline = Clock::now() + timeout;
  while (!(seenFluid && seenSolid)) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    auto r = channel_->receive(std::max(left, std::chrono::milliseconds(0)));
    if (!r)
      throw PeerError(std::string("coupler: no Hello from the ") +
                      (!seenFluid && !seenSolid ? "fluid and the solid"
                       : !seenFluid             ? "fluid"
                                                : "solid") +
                      " within " + formatSeconds(options_.connectTimeoutSeconds) +
                      " s at " + options_.endpoint + ": did it start, with the same endpoint?");
    auto refuse = [&](const std::string& why) {
      v1::Envelope e;
      e.mutable_error()->set_participant("coupler");
      e.mutable_error()->set_reason(why);
      try {
        channel_->send(e, r->from);
      } catch (...) {
      }
      throw CouplingError("coupler: refused the " + printableId(r->from) + ": " + why);
    };
    const auto& e = r->envelope;
    if (e.protocol_version() != kProtocolVersion)
      refuse("protocol version " + std::to_string(e.protocol_version()) +
             " is not supported; this coupler speaks version " +
             std::to_string(kProtocolVersion));
    if (e.body_case() != v1::Envelope::kHello)
      refuse("the first message must be Hello, got " + bodyName(e));
    const auto& h = e.hello();
    std::string role = roleOf(h.role());
    if (role != r->from)
      refuse("role '" + role + "' does not match the connection's routing id '" + printableId(r->from) +
             "' (must be 'fluid' or 'solid')");
    if ((role == "fluid" && seenFluid) || (role == "solid" && seenSolid))
      refuse("a " + role + " participant is already connected");
    if (h.case_hash() != options_.caseHash)
      refuse("case hash " + h.case_hash() + " differs from the coupler's " + options_.caseHash +
             ": the participants must be started with the same case file");
    (role == "fluid" ? fluidCheckpoints_ : solidCheckpoints_) = h.supports_checkpoints();
    (role == "fluid" ? seenFluid : seenSolid) = true;
    (role == "fluid" ? fluidName_ : solidName_) = h.participant();
    spdlog::info("{} connected as the {} ({})", h.participant(), role, h.program());
  }
  const bool both = fluidCheckpoints_ && solidCheckpoints_;
  if (options_.restartWindow > 0 && !both) {
    const std::string why = std::string("a restart needs both sides to load checkpoints; the ") +
                            (!fluidCheckpoints_ ? "fluid (" + fluidName_ + ")" : "solid (" + solidName_ + ")") +
                            " cannot";
    stopAll(why);
    throw CouplingError("coupler: " + why);
  }
  checkpointEvery_ = options_.checkpointEvery;
  if (checkpointEvery_ > 0 && !both) {
    spdlog::warn("checkpoints are off: the {} ({}) cannot write them",
                 !fluidCheckpoints_ ? "fluid" : "solid", !fluidCheckpoints_ ? fluidName_ : solidName_);
    checkpointEvery_ = 0;
  }
  for (const char* peer : {"fluid", "solid"}) {
    v1::Envelope e;
    auto* w = e.mutable_welcome();
    w->set_checkpoint_every(checkpointEvery_);
    if (checkpointEvery_ > 0 || options_.restartWindow > 0) w->set_checkpoint_dir(options_.checkpointDir);
    w->set_restart_window(options_.restartWindow);
    w->set_window_size(options_.windowSize);
    w->set_start_time(options_.startTime);
    w->set_end_time(options_.endTime);
    w->set_windows(windows_);
    w->set_scheme("serial_explicit");
    w->set_timeout_s(options_.timeoutSeconds);
    w->set_heartbeat_interval_s(options_.heartbeatSeconds);
    channel_->send(e, peer);
  }
}

bool Coupler::checkpointDue(std::uint64_t n) const {
  return checkpointEvery_ > 0 && n > 0 && n % checkpointEvery_ == 0 && n != options_.restartWindow;
}

void Coupler::awaitCheckpoints(std::uint64_t n) {
  // The fluid saves right after its forces of window n-1, the solid after computing that
  // window, so the fluid's CheckpointDone usually comes first, but either order is fine. The
  // solid's InterfaceState follows its CheckpointDone at once: keep it for runWindow.
  bool done[2] = {false, false};  // fluid, solid
  const auto timeout = millis(options_.timeoutSeconds);
  const auto slice = std::max(millis(options_.heartbeatSeconds), std::chrono::milliseconds(1));
  auto deadline = Clock::now() + timeout;
  while (!(done[0] && done[1])) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0)
      throw PeerError(std::string("coupler: no CheckpointDone of window ") + std::to_string(n) +
                      " from the " + (!done[0] ? "fluid (" + fluidName_ + ")" : "solid (" + solidName_ + ")") +
                      " within " + formatSeconds(options_.timeoutSeconds) + " s: it is dead or hung");
    auto r = channel_->receive(std::min(left, slice));
    if (channel_->secondsSinceSend() >= options_.heartbeatSeconds) {
      if (!done[0]) sendHeartbeat("fluid");
      if (!done[1]) sendHeartbeat("solid");
    }
    if (!r) continue;
    auto& e = r->envelope;
    refuseVersionOrError(*r);
    if (r->from != "fluid" && r->from != "solid")
      throw CouplingError("coupler: a message from an unknown peer '" + printableId(r->from) + "'");
    const int k = r->from == "fluid" ? 0 : 1;
    if (e.body_case() == v1::Envelope::kHeartbeat) {
      deadline = Clock::now() + timeout;
      continue;
    }
    if (e.body_case() == v1::Envelope::kCheckpointDone && !done[k]) {
      if (e.checkpoint_done().window() != n)
        throw CouplingError("coupler: CheckpointDone from the " + printableId(r->from) + " is for window " +
                            std::to_string(e.checkpoint_done().window()) + ", expected " +
                            std::to_string(n));
      done[k] = true;
      deadline = Clock::now() + timeout;
      continue;
    }
    if (k == 1 && done[1] && e.body_case() == v1::Envelope::kState && !pendingSolid_) {
      pendingSolid_ = std::make_unique<Received>(std::move(*r));
      continue;
    }
    throw CouplingError("coupler: expected CheckpointDone of window " + std::to_string(n) +
                        " from the " + printableId(r->from) + ", got " + bodyName(e) + " (messages out of order)");
  }
  // A restart keeps the record's first n rows: they must be in the file before `latest` says so.
  if (record_) record_->flush();
  CouplerCheckpoint c;
  c.window = n;
  c.time = options_.startTime + static_cast<double>(n) * options_.windowSize;
  c.largestResidual = largestResidual_;
  c.caseHash = options_.caseHash;
  writeCouplerCheckpoint(options_.checkpointDir, c);
  spdlog::info("checkpoint of window {} (t = {} s) written", n, c.time);
}

bool Coupler::relayTo(const std::string& peer, Received& r, bool last) {
  auto& e = r.envelope;
  const bool senderSetLast = e.has_state() ? e.state().final_window() : e.forces().final_window();
  try {
    if (senderSetLast && !last) {  // only an encoding afresh can clear it (rare: not our sides)
      if (e.has_state()) {
        BulkScalars s = scalarsOf(e.state());
        s.finalWindow = false;
        return channel_->sendState(s, r.stateView(), peer);
      }
      BulkScalars s = scalarsOf(e.forces());
      s.finalWindow = false;
      return channel_->sendForces(s, r.forcesView(), peer);
    }
    v1::Envelope changes;
    if (last && e.has_state()) changes.mutable_state()->set_final_window(true);
    if (last && e.has_forces()) changes.mutable_forces()->set_final_window(true);
    return channel_->forward(r, changes, peer);
  } catch (const PeerError& err) {
    throw PeerError("coupler: lost the connection to the " + peer + " (" +
                    (peer == "fluid" ? fluidName_ : solidName_) +
                    "): it exited or was killed (" + err.what() + ")");
  }
}

void Coupler::runWindow(std::uint64_t n) {
  if (checkpointDue(n)) awaitCheckpoints(n);
  const bool last = n + 1 == windows_;
  // The messages are checked inside the frames they came in and passed on as those frames,
  // their sequence restamped in place (perf, 10 k particles: copying them out and encoding them
  // again was most of the hub's time; 100 k: then the copy to append a tail); only an exchange
  // record copies them out. A frame passed on is gone: what is read from it comes first.
  // 1. solid -> coupler: the interface state at t_n.
  Received in = receiveFrom("solid", v1::Envelope::kState, "InterfaceState");
  auto relayStart = Clock::now();
  const auto& state = in.envelope.state();
  WindowRecord w;
  w.window = n;
  w.time = options_.startTime + static_cast<double>(n) * options_.windowSize;
  w.solidCompute = state.compute_s();
  w.solidWait = state.wait_s();
  if (state.window() != n)
    throw CouplingError("coupler: InterfaceState from the solid is for window " +
                        std::to_string(state.window()) + ", expected " + std::to_string(n));
  const InterfaceStateView stateArrays = in.stateView();  // in the frame as it came
  const std::string solid = "solid (" + solidName_ + ")";
  validateShape(stateArrays, solid);
  if (!in.bulk) validateValues(stateArrays, solid);  // parsed by protobuf: not in the frame
  if (record_) state_ = in.toState();
  stateIds_ = in.sharedIds();
  // 2. coupler -> fluid; the values in the frame are checked as they are relayed.
  if (!relayTo("fluid", in, last)) failValues(stateArrays, solid);
  double relay = std::chrono::duration<double>(Clock::now() - relayStart).count();
  // 3. fluid -> coupler: window-averaged forces; the ids must be the state's.
  Received out = receiveFrom("fluid", v1::Envelope::kForces, "InterfaceForces");
  relayStart = Clock::now();
  const auto& forces = out.envelope.forces();
  w.fluidCompute = forces.compute_s();
  w.fluidWait = forces.wait_s();
  if (forces.window() != n)
    throw CouplingError("coupler: InterfaceForces from the fluid is for window " +
                        std::to_string(forces.window()) + ", expected " + std::to_string(n));
  const InterfaceForcesView forceArrays = out.forcesView();
  const std::string fluid = "fluid (" + fluidName_ + ")";
  validateShape(forceArrays, *stateIds_, fluid);
  if (!out.bulk) validateValues(forceArrays, fluid);  // parsed by protobuf: not in the frame
  // Newton's third law: total force on the solid + total force of the solid on the fluid = 0.
  for (std::size_t k = 0; k < forceArrays.fx.size(); ++k) {
    w.forceX += forceArrays.fx[k];
    w.forceY += forceArrays.fy[k];
  }
  w.residual = std::hypot(w.forceX + forces.reaction_x(), w.forceY + forces.reaction_y());
  w.interfaceParticles = stateIds_->size();
  largestResidual_ = std::max(largestResidual_, w.residual);
  if (record_) forces_ = out.toForces();
  // 4. coupler -> solid; the values checked as they are relayed.
  if (!relayTo("solid", out, last)) failValues(forceArrays, fluid);
  relay += std::chrono::duration<double>(Clock::now() - relayStart).count();
  w.relaySeconds = relay;
  if (record_) record_->append(w, state_, forces_);
  if (onWindow_) onWindow_(w);
}

void Coupler::farewell() {
  // Both Goodbyes, in either order; heartbeats are ignored, anything else is an error.
  bool done[2] = {false, false};  // fluid, solid
  const auto timeout = millis(options_.timeoutSeconds);
  auto deadline = Clock::now() + timeout;
  while (!(done[0] && done[1])) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    auto r = channel_->receive(std::max(left, std::chrono::milliseconds(0)));
    if (!r)
      throw PeerError(std::string("coupler: no Goodbye from the ") +
                      (!done[0] ? "fluid (" + fluidName_ + ")" : "solid (" + solidName_ + ")") +
                      " within " + formatSeconds(options_.timeoutSeconds) + " s after the last window");
    const auto& e = r->envelope;
    refuseVersionOrError(*r);
    if (e.body_case() == v1::Envelope::kHeartbeat) continue;
    if (e.body_case() != v1::Envelope::kGoodbye || (r->from != "fluid" && r->from != "solid"))
      throw CouplingError("coupler: expected Goodbye after the last window, got " + bodyName(e) +
                          " from the " + printableId(r->from));
    done[r->from == "fluid" ? 0 : 1] = true;
    if (record_) {
      record_->setAttribute(r->from + "_compute_s", e.goodbye().compute_s());
      record_->setAttribute(r->from + "_wait_s", e.goodbye().wait_s());
    }
  }
}

void Coupler::run() {
  try {
    channel_ = std::make_unique<Channel>(Channel::Kind::Router, options_.endpoint);
    if (!options_.recordPath.empty()) {
      record_ = std::make_unique<ExchangeRecord>(options_.recordPath, options_.recordMessages,
                                                 options_.restartWindow);
      record_->setAttribute("case_hash", options_.caseHash);
      record_->setAttribute("window_size", options_.windowSize);
      record_->setAttribute("protocol_version", static_cast<double>(kProtocolVersion));
      // The schedule, for replay (Replay.hpp).
      record_->setAttribute("start_time", options_.startTime);
      record_->setAttribute("end_time", options_.endTime);
      record_->setAttribute("windows", static_cast<double>(windows_));
    }
    spdlog::info("coupler listening at {}: {} windows of {} s", options_.endpoint, windows_,
                 options_.windowSize);
    if (options_.restartWindow >= windows_)
      throw CouplingError("coupler: cannot restart at window " +
                          std::to_string(options_.restartWindow) + " of " + std::to_string(windows_));
    largestResidual_ = options_.restartLargestResidual;
    handshake();
    if (options_.restartWindow > 0)
      spdlog::info("restarting at window {} (t = {} s)", options_.restartWindow,
                   options_.startTime + static_cast<double>(options_.restartWindow) * options_.windowSize);
    for (std::uint64_t n = options_.restartWindow; n < windows_; ++n) runWindow(n);
    farewell();
    if (record_) record_->setAttribute("largest_residual", largestResidual_);
  } catch (const std::exception& e) {
    stopAll(e.what());
    throw;
  }
}

}  // namespace sphdem::coupling
