#include "InterfaceData.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "Protocol.hpp"

namespace sphdem::coupling {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void checkLength(std::size_t n, std::size_t expected, const char* message, const char* field,
                 const std::string& from) {
  if (n != expected)
    throw CouplingError(std::string(message) + " from the " + from + ": field '" + field +
                        "' has " + std::to_string(n) + " values but 'ids' has " +
                        std::to_string(expected) + "; all arrays must be of equal length");
}

// Tests on the bits of a double's high 32-bit word: finite iff the exponent bits are not all
// ones; > 0 iff also the sign bit is clear and some bit is set. 32-bit integer tests vectorise
// on plain x86-64 (SSE2); the floating-point compare did not (it may trap), and the early-exit
// loop before it was the hub's largest single cost after the copies (perf, 10 k-particle
// exchange).
constexpr std::uint32_t kExponentBits = 0x7ff00000;
constexpr std::size_t kHighWord = std::endian::native == std::endian::little ? 1 : 0;

/// The high (k = kHighWord) or low 32-bit word of element i.
std::uint32_t word(const DoubleArray& v, std::size_t i, std::size_t k) {
  std::uint32_t w;
  std::memcpy(&w, v.bytes() + 8 * i + 4 * k, 4);
  return w;
}

/// True if every value is finite: one branch-free pass. Only a failure looks for the index.
bool allFinite(const DoubleArray& v) {
  std::uint32_t bad = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    bad |= (word(v, i, kHighWord) & kExponentBits) == kExponentBits;
  return bad == 0;
}

/// True if every value is finite and > 0.
bool allFinitePositive(const DoubleArray& v) {
  std::uint32_t bad = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::uint32_t high = word(v, i, kHighWord), low = word(v, i, 1 - kHighWord);
    bad |= ((high & kExponentBits) == kExponentBits) | (high >> 31) | ((high | low) == 0);
  }
  return bad == 0;
}

void checkFinite(const DoubleArray& v, std::span<const std::int64_t> ids, const char* message,
                 const char* field, const std::string& from) {
  if (allFinite(v)) return;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw CouplingError(std::string(message) + " from the " + from + ": field '" + field +
                          "' of particle id " + std::to_string(ids[k]) + " (index " +
                          std::to_string(k) + ") is " + number(v[k]) +
                          "; values must be finite");
}

/// True if the ids increase strictly (branch-free, vectorised), which proves them unique.
bool strictlyIncreasing(std::span<const std::int64_t> ids) {
  std::uint64_t bad = 0;
  for (std::size_t k = 1; k < ids.size(); ++k) bad |= ids[k - 1] >= ids[k];
  return bad == 0;
}

}  // namespace

const std::vector<std::string>& knownSchemes() {
  static const std::vector<std::string> names{"serial_explicit", "parallel_explicit",
                                              "serial_implicit", "parallel_implicit"};
  return names;
}

bool isImplicitScheme(const std::string& name) {
  return name == "serial_implicit" || name == "parallel_implicit";
}

bool isKnownScheme(const std::string& name) {
  return std::find(knownSchemes().begin(), knownSchemes().end(), name) != knownSchemes().end();
}

std::string knownSchemesText() {
  std::string text;
  for (const auto& n : knownSchemes()) text += (text.empty() ? "\"" : ", \"") + n + "\"";
  return text;
}

void validate(const WindowSchedule& w, const std::string& from) {
  const std::string msg = "invalid Welcome from the " + from + ": ";
  auto finite = [&](double v, const char* field) {
    if (!std::isfinite(v))
      throw CouplingError(msg + "'" + field + "' is " + number(v) + "; it must be finite");
  };
  finite(w.windowSize, "window_size");
  finite(w.startTime, "start_time");
  finite(w.endTime, "end_time");
  finite(w.timeoutSeconds, "timeout_s");
  finite(w.heartbeatSeconds, "heartbeat_interval_s");
  if (!(w.windowSize > 0))
    throw CouplingError(msg + "'window_size' is " + number(w.windowSize) + "; it must be > 0");
  if (!(w.endTime > w.startTime))
    throw CouplingError(msg + "'end_time' " + number(w.endTime) + " is not after 'start_time' " +
                        number(w.startTime));
  const double n = (w.endTime - w.startTime) / w.windowSize;
  if (!std::isfinite(n) || n > 1e15)
    throw CouplingError(msg + "(end_time - start_time) / window_size = " + number(n) +
                        " windows; at most 1e15 are allowed");
  if (w.windows == 0 || std::abs(static_cast<double>(w.windows) - n) > 1.0 + 1e-9 * n)
    throw CouplingError(msg + "'windows' is " + std::to_string(w.windows) + " but (end_time - " +
                        "start_time) / window_size = " + number(n) +
                        "; it must be that ratio rounded up");
  if (!w.scheme.empty() && !isKnownScheme(w.scheme))
    throw CouplingError(msg + "'scheme' is \"" + w.scheme + "\"; this library speaks " +
                        knownSchemesText());
  if (w.timeoutSeconds < 0 || w.timeoutSeconds > kMaxTimeoutSeconds)
    throw CouplingError(msg + "'timeout_s' is " + number(w.timeoutSeconds) +
                        "; it must be in [0, " + number(kMaxTimeoutSeconds) + "] s");
  if (w.heartbeatSeconds < 0 || w.heartbeatSeconds > kMaxTimeoutSeconds)
    throw CouplingError(msg + "'heartbeat_interval_s' is " + number(w.heartbeatSeconds) +
                        "; it must be in [0, " + number(kMaxTimeoutSeconds) + "] s");
  if (w.timeoutSeconds > 0 && w.heartbeatSeconds >= w.timeoutSeconds)
    throw CouplingError(msg + "'heartbeat_interval_s' " + number(w.heartbeatSeconds) +
                        " is not below 'timeout_s' " + number(w.timeoutSeconds) +
                        ": this side would be taken for dead between two heartbeats");
}

// The checked copies are also compiled for AVX2, picked at run time (GCC/Clang target_clones,
// as fluid_sph's neighbour loops; coupler/CMakeLists.txt sets SPHDEM_CHECK_CLONES on x86-64).
#if defined(SPHDEM_CHECK_CLONES)
#define SPHDEM_CHECK_CLONES_ATTR __attribute__((target_clones("avx2", "default")))
#else
#define SPHDEM_CHECK_CLONES_ATTR
#endif

namespace {

/// Finite values: each one loaded, stored and tested in one vectorised loop.
SPHDEM_CHECK_CLONES_ATTR bool copyFinite(unsigned char* out, const unsigned char* in,
                                         std::size_t n) {
  std::uint32_t bad = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, in + 8 * i, 8);
    std::memcpy(out + 8 * i, &bits, 8);
    bad |= (static_cast<std::uint32_t>(bits >> 32) & kExponentBits) == kExponentBits;
  }
  return bad == 0;
}

/// Finite values > 0: the test of allFinitePositive() does not vectorise fused with the copy,
/// so each 4 KiB chunk is copied, then tested while it is in L1.
SPHDEM_CHECK_CLONES_ATTR bool copyFinitePositive(unsigned char* out, const unsigned char* in,
                                                 std::size_t n) {
  constexpr std::size_t kChunk = 512;  // doubles
  bool ok = true;
  for (std::size_t k = 0; k < n; k += kChunk) {
    const std::size_t m = std::min(kChunk, n - k);
    std::memcpy(out + 8 * k, in + 8 * k, 8 * m);
    ok &= allFinitePositive(DoubleArray::atBytes(out + 8 * k, m));
  }
  return ok;
}

}  // namespace

bool allValuesOk(const DoubleArray& a, bool positive) {
  return positive ? allFinitePositive(a) : allFinite(a);
}

bool copyChecked(void* dst, const void* src, std::size_t n, bool positive) {
  auto* out = static_cast<unsigned char*>(dst);
  const auto* in = static_cast<const unsigned char*>(src);
  return positive ? copyFinitePositive(out, in, n) : copyFinite(out, in, n);
}

namespace {
bool copyInto(const DoubleArray& from, std::vector<double>& to, bool positive = false) {
  to.resize(from.size());
  return copyChecked(to.data(), from.bytes(), from.size(), positive);
}
}  // namespace

bool copyArraysChecked(const InterfaceStateView& v, InterfaceState& s) {
  s.ids.assign(v.ids.begin(), v.ids.end());
  bool ok = copyInto(v.x, s.x);
  ok &= copyInto(v.y, s.y);
  ok &= copyInto(v.vx, s.vx);
  ok &= copyInto(v.vy, s.vy);
  ok &= copyInto(v.radius, s.radius, true);
  return ok;
}

bool copyArraysChecked(const InterfaceForcesView& v, InterfaceForces& f) {
  f.ids.assign(v.ids.begin(), v.ids.end());
  bool ok = copyInto(v.fx, f.fx);
  ok &= copyInto(v.fy, f.fy);
  return ok;
}

void validateShape(const InterfaceStateView& s, const std::string& from) {
  const char* msg = "InterfaceState";
  const std::size_t n = s.ids.size();
  if (!std::isfinite(s.time))
    throw CouplingError(std::string(msg) + " from the " + from + ": 'time' is " +
                        number(s.time) + "; it must be finite");
  checkLength(s.x.size(), n, msg, "x", from);
  checkLength(s.y.size(), n, msg, "y", from);
  checkLength(s.vx.size(), n, msg, "vx", from);
  checkLength(s.vy.size(), n, msg, "vy", from);
  checkLength(s.radius.size(), n, msg, "radius", from);
  // Unique ids. Our solid sends them in increasing order: strictly increasing proves it in one
  // pass; only another order needs the sort (callgrind: the copy and sort were 17 % of a
  // 100 k-particle exchange, done three times per window).
  if (strictlyIncreasing(s.ids)) return;
  std::vector<std::int64_t> sorted(s.ids.begin(), s.ids.end());
  std::sort(sorted.begin(), sorted.end());
  auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    throw CouplingError(std::string(msg) + " from the " + from + ": particle id " +
                        std::to_string(*dup) + " appears more than once in 'ids'");
}

void validateValues(const InterfaceStateView& s, const std::string& from) {
  const char* msg = "InterfaceState";
  checkFinite(s.x, s.ids, msg, "x", from);
  checkFinite(s.y, s.ids, msg, "y", from);
  checkFinite(s.vx, s.ids, msg, "vx", from);
  checkFinite(s.vy, s.ids, msg, "vy", from);
  // Finite and > 0 in one pass; only a failure asks which (a non-finite radius is named so).
  if (allFinitePositive(s.radius)) return;
  checkFinite(s.radius, s.ids, msg, "radius", from);
  for (std::size_t k = 0; k < s.radius.size(); ++k)
    if (!(s.radius[k] > 0))
      throw CouplingError(std::string(msg) + " from the " + from + ": 'radius' of particle id " +
                          std::to_string(s.ids[k]) + " is " + number(s.radius[k]) +
                          "; radii must be > 0");
}

void validate(const InterfaceStateView& s, const std::string& from) {
  validateShape(s, from);
  validateValues(s, from);
}

void validateShape(const InterfaceForcesView& f, std::span<const std::int64_t> expectedIds,
                   const std::string& from) {
  const char* msg = "InterfaceForces";
  if (!std::isfinite(f.time))
    throw CouplingError(std::string(msg) + " from the " + from + ": 'time' is " +
                        number(f.time) + "; it must be finite");
  if (f.ids.size() != expectedIds.size())
    throw CouplingError(std::string(msg) + " from the " + from + ": " +
                        std::to_string(f.ids.size()) + " ids, but the InterfaceState of window " +
                        std::to_string(f.window) + " had " + std::to_string(expectedIds.size()));
  // The same list (a channel's memo shares one between the state and the forces): equal.
  if (f.ids.data() != expectedIds.data() &&
      !std::equal(f.ids.begin(), f.ids.end(), expectedIds.begin()))  // a memcmp
    for (std::size_t k = 0; k < f.ids.size(); ++k)
      if (f.ids[k] != expectedIds[k])
        throw CouplingError(std::string(msg) + " from the " + from + ": 'ids' index " +
                            std::to_string(k) + " is " + std::to_string(f.ids[k]) +
                            " but the state sent id " + std::to_string(expectedIds[k]) +
                            " there; forces must use the state's ids in the state's order");
  checkLength(f.fx.size(), f.ids.size(), msg, "fx", from);
  checkLength(f.fy.size(), f.ids.size(), msg, "fy", from);
  if (!std::isfinite(f.reactionX) || !std::isfinite(f.reactionY))
    throw CouplingError(std::string(msg) + " from the " + from +
                        ": 'reaction_x'/'reaction_y' must be finite");
}

void validateValues(const InterfaceForcesView& f, const std::string& from) {
  const char* msg = "InterfaceForces";
  checkFinite(f.fx, f.ids, msg, "fx", from);
  checkFinite(f.fy, f.ids, msg, "fy", from);
}

void failValues(const InterfaceStateView& s, const std::string& from) {
  validateValues(s, from);
  throw std::logic_error("InterfaceState from the " + from +
                         ": copyChecked found a wrong value that validateValues() does not");
}

void failValues(const InterfaceForcesView& f, const std::string& from) {
  validateValues(f, from);
  throw std::logic_error("InterfaceForces from the " + from +
                         ": copyChecked found a wrong value that validateValues() does not");
}

void validate(const InterfaceForcesView& f, std::span<const std::int64_t> expectedIds,
              const std::string& from) {
  validateShape(f, expectedIds, from);
  validateValues(f, from);
}

}  // namespace sphdem::coupling
