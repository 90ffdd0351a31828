#pragma once
// The hub's side of the stack's checkpoints (proto/README.md §10) during a run: when one is
// due, the CheckpointDone each side sends first at that window's start, and, once both came,
// the coupler's own part (Checkpoints.hpp: coupler.toml, then `latest`).
//
// A scheme owns the order of its window's messages, so it asks for these: it lists, per side,
// what that side still owes of window n-1, then expect(n, ...) adds the CheckpointDone(n),
// then the window's first messages; after the receive (and after recording every window
// before n) it calls commit().
#include <cstdint>
#include <string>
#include <vector>

#include "HubLink.hpp"

namespace sphdem::coupling {

class WindowRecorder;

class CheckpointSchedule {
 public:
  /// every = 0: no checkpoints. A restart does not checkpoint its first window again.
  CheckpointSchedule(std::uint64_t every, std::uint64_t restartWindow, std::string directory,
                     std::string caseHash, double startTime, double windowSize);

  bool due(std::uint64_t n) const;
  /// When due at n: appends each side's CheckpointDone(n) to `expected`; their indices, for
  /// commit(), are kept.
  void expect(std::uint64_t n, std::vector<Expected>& expected);
  /// When due at n: checks the CheckpointDone messages of expect() (window n), flushes the
  /// record and writes the coupler's checkpoint. Throws CouplingError on another window.
  void commit(std::uint64_t n, const std::vector<Received>& received, WindowRecorder& recorder);
  std::uint64_t every() const { return every_; }

 private:
  std::uint64_t every_, restartWindow_;
  std::string directory_, caseHash_;
  double startTime_, windowSize_;
  std::vector<std::size_t> pending_;  // indices of the CheckpointDone messages in `expected`
};

}  // namespace sphdem::coupling
