#pragma once
// The hub of a coupled run: binds the endpoint, handshakes the fluid and the solid, runs the
// serial-explicit window scheme, relays and checks interface data, records every window, and
// stops both sides cleanly when anything fails.
#include <functional>
#include <memory>
#include <string>

#include "InterfaceData.hpp"

namespace sphdem::coupling {
namespace v1 {
class Envelope;
}

class Channel;
struct Received;
class ExchangeRecord;

struct CouplerOptions {
  std::string endpoint;
  std::string caseHash;
  double windowSize = 1e-4;  // s
  double startTime = 0.0;    // s
  double endTime = 0.0;      // s
  double timeoutSeconds = 5;         // a participant silent this long is dead
  double heartbeatSeconds = 0.5;     // heartbeats to the participants while waiting
  double connectTimeoutSeconds = 60; // both must say Hello within this
  std::string recordPath;    // coupling.h5; empty = no record
  bool recordMessages = false;
  // Checkpoints: every `checkpointEvery` windows (0 = none) both sides save their state at
  // the window start under checkpointDir/wNNNNNN/; once both confirm, the coupler writes
  // coupler.json there and points checkpointDir/latest at it (see Checkpoints.hpp).
  std::uint64_t checkpointEvery = 0;
  std::string checkpointDir;
  // A restart: begin at this window (its checkpoint must exist), the record truncated to it.
  std::uint64_t restartWindow = 0;
  double restartLargestResidual = 0;
};

/// Per-window figures, as recorded.
struct WindowRecord {
  std::uint64_t window = 0;
  double time = 0;
  std::size_t interfaceParticles = 0;
  double forceX = 0, forceY = 0;  // N, total fluid force on the solid
  double residual = 0;            // N, |sum f_solid + sum f_fluid-from-solid|
  double fluidCompute = 0, fluidWait = 0, solidCompute = 0, solidWait = 0;  // s
  double relaySeconds = 0;        // coupler's own time to check and forward
};

class Coupler {
 public:
  explicit Coupler(CouplerOptions options);
  ~Coupler();
  /// Runs the whole coupled simulation. Throws CouplingError/PeerError naming the failing side
  /// after telling the other side to stop.
  void run();
  /// Called after each window (progress line, tests).
  void onWindow(std::function<void(const WindowRecord&)> f) { onWindow_ = std::move(f); }
  double largestResidual() const { return largestResidual_; }
  std::uint64_t windows() const { return windows_; }

 private:
  void handshake();
  void runWindow(std::uint64_t n);
  void farewell();
  /// Receives the next message that `from` must send (body `expected`), failing on a timeout,
  /// an Error, a message from the other side that is not a heartbeat, or a wrong body.
  Received receiveFrom(const std::string& from, int expected, const char* what,
                       bool heartbeatOther = true);
  void stopAll(const std::string& reason) noexcept;
  void sendHeartbeat(const std::string& peer);
  /// Passes a received state or forces message on to `peer` with final_window set as `last`:
  /// its bytes forwarded (Channel::forward) unless the sender set final_window itself. A lost
  /// connection becomes a PeerError naming the peer. The array values are checked on the way
  /// (Channel::forward, sendState): false, nothing sent, if one is not finite (or a radius not
  /// > 0); the caller's failValues() names it.
  bool relayTo(const std::string& peer, Received& r, bool last);
  /// Both CheckpointDone messages of window n (either order), then coupler.json and `latest`.
  void awaitCheckpoints(std::uint64_t n);
  bool checkpointDue(std::uint64_t n) const;

  CouplerOptions options_;
  std::unique_ptr<Channel> channel_;
  std::unique_ptr<ExchangeRecord> record_;
  std::uint64_t windows_ = 0;
  std::string fluidName_ = "fluid", solidName_ = "solid";
  InterfaceState state_;  // copies of the window's messages, for the exchange record only
  InterfaceForces forces_;
  /// The window's state ids, which the forces must match (shared with the received message).
  std::shared_ptr<const std::vector<std::int64_t>> stateIds_;
  double largestResidual_ = 0;
  bool fluidCheckpoints_ = false, solidCheckpoints_ = false;
  std::uint64_t checkpointEvery_ = 0;  // as agreed at the handshake
  // A message the solid sent ahead while we waited for the fluid (its InterfaceState after its
  // CheckpointDone): taken by the next receiveFrom("solid").
  std::unique_ptr<Received> pendingSolid_;
  std::function<void(const WindowRecord&)> onWindow_;
};

/// ceil((end - start) / window), robust to round-off when the ratio is an integer.
std::uint64_t windowCount(double start, double end, double window);

}  // namespace sphdem::coupling
