#pragma once
// The data that crosses the interface each window, as plain arrays (the solvers never see
// protobuf). Arrays are parallel: index k describes the particle ids[k].
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace sphdem::coupling {

/// Solid interface particles at the start of a window (t_n).
struct InterfaceState {
  std::uint64_t window = 0;
  double time = 0.0;
  std::vector<std::int64_t> ids;
  std::vector<double> x, y;    // m
  std::vector<double> vx, vy;  // m/s
  std::vector<double> radius;  // m
  bool finalWindow = false;
  std::uint32_t iteration = 0;  // implicit schemes: the window's iteration (set by the library)
  bool windowEnd = false;       // the state at the window's end, t_n+1 (implicit schemes)
  std::size_t size() const { return ids.size(); }
  void resize(std::size_t n) {
    ids.resize(n);
    x.resize(n);
    y.resize(n);
    vx.resize(n);
    vy.resize(n);
    radius.resize(n);
  }
};

/// Window-averaged fluid force on each interface particle (same ids, same order as the state).
struct InterfaceForces {
  std::uint64_t window = 0;
  double time = 0.0;
  std::vector<std::int64_t> ids;
  std::vector<double> fx, fy;    // N
  double reactionX = 0.0;        // N, sum of the forces the solid applied on the fluid
  double reactionY = 0.0;
  bool finalWindow = false;
  std::uint32_t iteration = 0;  // implicit schemes: the window's iteration (set by the library)
  std::size_t size() const { return ids.size(); }
};

/// The window schedule a Welcome carries (proto/README.md §2).
struct WindowSchedule {
  double windowSize = 0, startTime = 0, endTime = 0;  // s
  std::uint64_t windows = 0;
  std::string scheme;
  double timeoutSeconds = 0;    // 0: the participant keeps its own
  double heartbeatSeconds = 0;  // 0: no heartbeats
};

/// The longest deadline a Welcome may ask for (about 115 days; a debugging session uses 1 day).
inline constexpr double kMaxTimeoutSeconds = 1e7;

/// The coupling schemes (Welcome.scheme) this library takes part in. Each side sees the
/// serial scheme's messages in either explicit scheme; the implicit ones add the window end
/// and the coupler's verdict per iteration (proto/README.md §3).
const std::vector<std::string>& knownSchemes();
bool isKnownScheme(const std::string& name);
/// The schemes that iterate windows (a participant must be able to redo one).
bool isImplicitScheme(const std::string& name);
/// The names quoted, for messages: "\"serial_explicit\", \"parallel_explicit\"".
std::string knownSchemesText();

/// Throws CouplingError naming `from` and the field unless every time is finite, window_size
/// > 0, end_time > start_time, windows is ceil((end - start) / window_size) (within one, for
/// round-off), the scheme is one of knownSchemes() (or empty: "serial_explicit"), and timeout_s
/// and heartbeat_interval_s are in [0, kMaxTimeoutSeconds].
void validate(const WindowSchedule& w, const std::string& from);

static_assert(std::endian::native == std::endian::little,
              "DoubleArray reads the wire's little-endian doubles as this host's own");

/// `size()` doubles at any byte address: a std::vector's, or a packed field inside a received
/// frame (InterfaceWire.hpp), which has no alignment, so it is read element by element through
/// memcpy (one unaligned load) instead of being copied into an aligned array first.
class DoubleArray {
 public:
  DoubleArray() = default;
  DoubleArray(std::span<const double> v)  // NOLINT: a vector or span is a DoubleArray
      : bytes_(reinterpret_cast<const unsigned char*>(v.data())), size_(v.size()) {}
  DoubleArray(const std::vector<double>& v) : DoubleArray(std::span<const double>(v)) {}  // NOLINT
  /// `n` little-endian doubles starting at `bytes`.
  static DoubleArray atBytes(const void* bytes, std::size_t n) {
    DoubleArray a;
    a.bytes_ = static_cast<const unsigned char*>(bytes);
    a.size_ = n;
    return a;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const unsigned char* bytes() const { return bytes_; }
  double operator[](std::size_t k) const {
    double v;
    std::memcpy(&v, bytes_ + 8 * k, 8);
    return v;
  }

 private:
  const unsigned char* bytes_ = nullptr;
  std::size_t size_ = 0;
};

/// The arrays of an InterfaceState wherever they live (these structs, a decoded message:
/// Messages.hpp, or a received frame read in place: InterfaceWire.hpp), so that a relay can
/// check a message without copying it.
struct InterfaceStateView {
  double time = 0.0;
  std::span<const std::int64_t> ids;
  DoubleArray x, y, vx, vy, radius;
};
struct InterfaceForcesView {
  std::uint64_t window = 0;
  double time = 0.0;
  std::span<const std::int64_t> ids;
  DoubleArray fx, fy;
  double reactionX = 0.0, reactionY = 0.0;
};
inline InterfaceStateView view(const InterfaceState& s) {
  return {s.time, s.ids, s.x, s.y, s.vx, s.vy, s.radius};
}
inline InterfaceForcesView view(const InterfaceForces& f) {
  return {f.window, f.time, f.ids, f.fx, f.fy, f.reactionX, f.reactionY};
}

/// Copies `n` doubles from `src` to `dst` (any alignment) and says whether all were finite
/// (with `positive`, also > 0), in one pass: each value tested as it is copied (radii: each
/// 4 KiB chunk right after its copy, in L1). (perf, 10 k-particle exchange: checking the arrays separately, in the sender, the
/// coupler and the receiver, was 10 % of the samples, as much as the copies themselves.)
bool copyChecked(void* dst, const void* src, std::size_t n, bool positive = false);
/// The same test without a copy: every value finite (with `positive`, also > 0).
bool allValuesOk(const DoubleArray& a, bool positive = false);

/// The arrays of `v` into `s` (one copy each, into arrays of the same length where they are;
/// the other fields are left as they are), the values checked on the way (copyChecked;
/// radius > 0): false if one is not finite (or a radius not > 0).
bool copyArraysChecked(const InterfaceStateView& v, InterfaceState& s);
bool copyArraysChecked(const InterfaceForcesView& v, InterfaceForces& f);

/// validate() is validateShape() then validateValues(). A side that copies the arrays anyway
/// checks the shape first, copies with copyArraysChecked() (or encodes, or relays with the
/// check), and calls validateValues() only when that says a value is wrong, for the message.
/// Shape: the time finite, the arrays of equal length, the ids unique (forces: the expected).
/// Values: every value finite, every radius > 0; the error names the field and the particle.
void validateShape(const InterfaceStateView& s, const std::string& from);
void validateValues(const InterfaceStateView& s, const std::string& from);
void validateShape(const InterfaceForcesView& f, std::span<const std::int64_t> expectedIds,
                   const std::string& from);
void validateValues(const InterfaceForcesView& f, const std::string& from);
/// For a copy or encoding whose check said a value is wrong: throws validateValues()'s error
/// (std::logic_error if it finds none: the two checks would disagree).
[[noreturn]] void failValues(const InterfaceStateView& s, const std::string& from);
[[noreturn]] void failValues(const InterfaceForcesView& f, const std::string& from);

/// Throws CouplingError naming `from`, the field and the offending index if the arrays differ
/// in length, an id repeats, a radius is not > 0 or a value (or the time) is not finite.
void validate(const InterfaceStateView& s, const std::string& from);
inline void validate(const InterfaceState& s, const std::string& from) { validate(view(s), from); }
/// As above for forces, and the ids must equal `expectedIds` element by element.
void validate(const InterfaceForcesView& f, std::span<const std::int64_t> expectedIds,
              const std::string& from);
inline void validate(const InterfaceForces& f, std::span<const std::int64_t> expectedIds,
                     const std::string& from) {
  validate(view(f), expectedIds, from);
}

}  // namespace sphdem::coupling
