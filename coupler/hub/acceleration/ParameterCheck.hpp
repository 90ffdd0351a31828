#pragma once
// Range checks of an acceleration's parameters. A value out of range is a ConfigError that
// names the method, the parameter (by its case-file key) and what is allowed, e.g.
//   acceleration "aitken": relaxation = 1.5 is outside (0, 1]
#include <string_view>

namespace sphdem::coupling::acceleration {

/// lo < value <= hi.
void requireOpenClosed(std::string_view method, std::string_view key, double value, double lo,
                       double hi);
/// lo <= value < hi.
void requireClosedOpen(std::string_view method, std::string_view key, double value, double lo,
                       double hi);
/// lo < value, finite.
void requireAbove(std::string_view method, std::string_view key, double value, double lo);
/// lo <= value, finite.
void requireAtLeast(std::string_view method, std::string_view key, double value, double lo);
/// lo <= value.
void requireAtLeast(std::string_view method, std::string_view key, long long value, long long lo);

}  // namespace sphdem::coupling::acceleration
