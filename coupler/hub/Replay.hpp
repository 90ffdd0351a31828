#pragma once
// Replay: the coupler stands in for everything but one solver. From a coupling.h5 recorded with
// `[coupling] record_messages = true` it plays the hub AND the other participant:
//   for the solid: handshakes the solid; each window receives its InterfaceState, compares it
//                  with the recorded one, and answers with the recorded InterfaceForces;
//   for the fluid: handshakes the fluid; each window sends the recorded InterfaceState,
//                  receives the fluid's InterfaceForces and compares them with the record.
// So one side can be rerun alone (under a debugger) on exactly the inputs it saw. The
// comparison is bitwise by default (same build, same thread count: identical), or relative
// within `tolerance`.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "InterfaceData.hpp"
#include "Protocol.hpp"

namespace sphdem::coupling {

class Channel;

/// What a record holds for replay: the schedule and every window's messages.
struct RecordedRun {
  double windowSize = 0, startTime = 0, endTime = 0;
  std::uint64_t windows = 0;
  std::string caseHash;  // of the case the record was made with ("" if not stored)
  std::string scheme;    // the coupling scheme it was recorded with
  std::vector<double> times;  // t_n of each window
  /// Window n's state and forces (forces ids = state ids).
  InterfaceState state(std::uint64_t n) const;
  InterfaceForces forces(std::uint64_t n) const;
  std::string path;
  /// Reads the schedule; throws CouplingError if the file is not a record with messages.
  static RecordedRun open(const std::string& path);
};

struct ReplayOptions {
  std::string endpoint;
  std::string caseHash;           // of the case file given to the replay (the side must match)
  std::string recordPath;         // coupling.h5 with /messages
  Role side = Role::Solid;        // the solver that runs for real
  double timeoutSeconds = 5;      // the side silent this long is dead
  double heartbeatSeconds = 0.5;
  double connectTimeoutSeconds = 60;
  double tolerance = 0;           // 0: bitwise; else |a - b| <= tolerance * max(|a|, |b|)
};

struct ReplayResult {
  std::uint64_t windows = 0;            // windows replayed
  std::uint64_t differingWindows = 0;   // windows where the side's message differed
  std::optional<std::string> firstDifference;  // "window k, field x, id i: a vs b"
  bool aborted = false;                 // the ids differed: the record could not be applied
  bool identical() const { return !firstDifference; }
  /// The verdict line ("replay: N windows, state identical to the record" / "... first
  /// difference at window k, field x, id i: a vs b").
  std::string verdict(Role side) const;
};

class Replay {
 public:
  explicit Replay(ReplayOptions options);
  ~Replay();
  /// Runs the replay to the end (or until the side's ids differ from the record's). Throws
  /// CouplingError/PeerError on protocol failures, after telling the side to stop.
  ReplayResult run();
  const RecordedRun& record() const { return record_; }

 private:
  void handshake();
  /// The next message from the side into `received` (a Received), heartbeats skipped.
  void receive(int expected, const char* what, void* received);
  void runSolidWindow(std::uint64_t n, ReplayResult& r);
  void runFluidWindow(std::uint64_t n, ReplayResult& r);
  void farewell();
  void stop(const std::string& reason) noexcept;
  /// Compares `got` with `want`; on the first difference in this window fills `where`.
  bool same(double want, double got) const;

  ReplayOptions options_;
  RecordedRun record_;
  std::unique_ptr<Channel> channel_;
  std::string peer_, peerName_;  // the role replayed for, the participant's name
  std::string peerId_;           // its routing id, once its Hello came
};

}  // namespace sphdem::coupling
