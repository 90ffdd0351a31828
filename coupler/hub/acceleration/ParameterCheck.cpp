#include "acceleration/ParameterCheck.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "common/Error.hpp"

namespace sphdem::coupling::acceleration {
namespace {

template <class T>
[[noreturn]] void fail(std::string_view method, std::string_view key, T value,
                       std::string_view allowed) {
  std::ostringstream s;
  s << "acceleration \"" << method << "\": " << key << " = " << value << " is outside " << allowed;
  throw ConfigError(s.str());
}

template <class T>
std::string text(T v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void requireOpenClosed(std::string_view method, std::string_view key, double value, double lo,
                       double hi) {
  // Written so that NaN fails too.
  if (!(value > lo && value <= hi))
    fail(method, key, value, "(" + text(lo) + ", " + text(hi) + "]");
}

void requireClosedOpen(std::string_view method, std::string_view key, double value, double lo,
                       double hi) {
  if (!(value >= lo && value < hi))
    fail(method, key, value, "[" + text(lo) + ", " + text(hi) + ")");
}

void requireAbove(std::string_view method, std::string_view key, double value, double lo) {
  if (!(value > lo && std::isfinite(value))) fail(method, key, value, "(" + text(lo) + ", inf)");
}

void requireAtLeast(std::string_view method, std::string_view key, double value, double lo) {
  if (!(value >= lo && std::isfinite(value))) fail(method, key, value, "[" + text(lo) + ", inf)");
}

void requireAtLeast(std::string_view method, std::string_view key, long long value, long long lo) {
  if (value < lo) fail(method, key, value, "[" + text(lo) + ", inf)");
}

}  // namespace sphdem::coupling::acceleration
