#pragma once
// One coupling scheme: the order of a window's messages between the hub and its two sides
// (proto/README.md §3), what the hub checks of them and what it records. The Coupler
// handshakes, then calls runWindow(n) for each window in turn and, after the last, takes what
// the sides still owe together with their Goodbyes;
// SchemeRegistry.hpp makes a scheme by its [coupling] scheme name. One file per scheme.
#include <cstdint>
#include <string_view>
#include <vector>

namespace sphdem::coupling {

class HubLink;
class CheckpointSchedule;
class WindowRecorder;
struct Expected;
struct Received;

/// The window schedule: window n runs from time(n) to time(n + 1).
struct WindowClock {
  double startTime = 0, windowSize = 0;  // s
  std::uint64_t windows = 0;
  double time(std::uint64_t n) const { return startTime + static_cast<double>(n) * windowSize; }
  bool isLast(std::uint64_t n) const { return n + 1 == windows; }
};

/// What a scheme works with, all owned by the Coupler.
struct SchemeContext {
  HubLink& link;                    // every message in and out, with deadlines
  WindowClock clock;
  CheckpointSchedule& checkpoints;  // the stack's checkpoints at window starts
  WindowRecorder& recorder;         // every accepted window goes here
};

class CouplingScheme {
 public:
  virtual ~CouplingScheme() = default;
  /// The [coupling] scheme name ("serial_explicit", ...), also Welcome.scheme.
  virtual std::string_view name() const = 0;
  /// Window n, from the sides' first messages of the window to its acceptance. Throws
  /// CouplingError/PeerError, or NumericalError for an implicit window that did not converge
  /// (the Coupler then stops both sides).
  virtual void runWindow(std::uint64_t n) = 0;
  /// After the last window: appends what the sides still owe before their Goodbye (the
  /// Coupler receives them with the Goodbyes, which may come between them), ...
  virtual void expectAfterLastWindow(std::vector<Expected>& /*expected*/) {}
  /// ... and takes them: `received` starts with the messages appended above, in their order.
  virtual void takeAfterLastWindow(std::vector<Received>& /*received*/) {}
};

}  // namespace sphdem::coupling
