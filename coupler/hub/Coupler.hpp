#pragma once
// The hub of a coupled run: binds the endpoint, handshakes the participants into its
// ParticipantTable, runs the coupling scheme window after window (schemes/, one file each,
// chosen by name: SchemeRegistry.hpp), records every window, and stops both sides cleanly
// when anything fails.
#include <functional>
#include <memory>
#include <string>

#include "InterfaceData.hpp"
#include "ParticipantTable.hpp"
#include "WindowRecord.hpp"
#include "schemes/ImplicitOptions.hpp"

namespace sphdem::coupling {

class HubLink;
class ExchangeRecord;
class CouplingScheme;

struct CouplerOptions {
  std::string endpoint;
  std::string caseHash;
  std::string scheme = "serial_explicit";  // SchemeRegistry.hpp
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
  /// The implicit schemes' iterations: limits, acceleration (schemes/ImplicitOptions.hpp).
  ImplicitOptions implicit;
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
  void openRecord();
  void handshake();
  /// Refuses the side that sent Hello `r` (Error to it), throwing CouplingError with `why`.
  [[noreturn]] void refuse(const std::string& routingId, const std::string& why);
  void welcome();
  void farewell(CouplingScheme& scheme);

  CouplerOptions options_;
  std::uint64_t windows_ = 0;
  ParticipantTable participants_;
  std::unique_ptr<HubLink> link_;
  std::unique_ptr<ExchangeRecord> record_;
  std::uint64_t checkpointEvery_ = 0;  // as agreed at the handshake
  double largestResidual_ = 0;
  std::function<void(const WindowRecord&)> onWindow_;
};

/// ceil((end - start) / window), robust to round-off when the ratio is an integer.
std::uint64_t windowCount(double start, double end, double window);

}  // namespace sphdem::coupling
