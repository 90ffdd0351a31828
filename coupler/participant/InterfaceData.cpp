#include "InterfaceData.hpp"

#include <algorithm>
#include <cmath>

#include "Protocol.hpp"

namespace sphdem::coupling {
namespace {

void checkLength(std::size_t n, std::size_t expected, const char* message, const char* field,
                 const std::string& from) {
  if (n != expected)
    throw CouplingError(std::string(message) + " from the " + from + ": field '" + field +
                        "' has " + std::to_string(n) + " values but 'ids' has " +
                        std::to_string(expected) + "; all arrays must be of equal length");
}

void checkFinite(const std::vector<double>& v, const std::vector<std::int64_t>& ids,
                 const char* message, const char* field, const std::string& from) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw CouplingError(std::string(message) + " from the " + from + ": field '" + field +
                          "' of particle id " + std::to_string(ids[k]) + " (index " +
                          std::to_string(k) + ") is " + std::to_string(v[k]) +
                          "; values must be finite");
}

}  // namespace

void validate(const InterfaceState& s, const std::string& from) {
  const char* msg = "InterfaceState";
  const std::size_t n = s.ids.size();
  checkLength(s.x.size(), n, msg, "x", from);
  checkLength(s.y.size(), n, msg, "y", from);
  checkLength(s.vx.size(), n, msg, "vx", from);
  checkLength(s.vy.size(), n, msg, "vy", from);
  checkLength(s.radius.size(), n, msg, "radius", from);
  checkFinite(s.x, s.ids, msg, "x", from);
  checkFinite(s.y, s.ids, msg, "y", from);
  checkFinite(s.vx, s.ids, msg, "vx", from);
  checkFinite(s.vy, s.ids, msg, "vy", from);
  checkFinite(s.radius, s.ids, msg, "radius", from);
  for (std::size_t k = 0; k < n; ++k)
    if (!(s.radius[k] > 0))
      throw CouplingError(std::string(msg) + " from the " + from + ": 'radius' of particle id " +
                          std::to_string(s.ids[k]) + " is " + std::to_string(s.radius[k]) +
                          "; radii must be > 0");
  std::vector<std::int64_t> sorted = s.ids;
  std::sort(sorted.begin(), sorted.end());
  auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end())
    throw CouplingError(std::string(msg) + " from the " + from + ": particle id " +
                        std::to_string(*dup) + " appears more than once in 'ids'");
}

void validate(const InterfaceForces& f, const std::vector<std::int64_t>& expectedIds,
              const std::string& from) {
  const char* msg = "InterfaceForces";
  if (f.ids.size() != expectedIds.size())
    throw CouplingError(std::string(msg) + " from the " + from + ": " +
                        std::to_string(f.ids.size()) + " ids, but the InterfaceState of window " +
                        std::to_string(f.window) + " had " + std::to_string(expectedIds.size()));
  for (std::size_t k = 0; k < f.ids.size(); ++k)
    if (f.ids[k] != expectedIds[k])
      throw CouplingError(std::string(msg) + " from the " + from + ": 'ids' index " +
                          std::to_string(k) + " is " + std::to_string(f.ids[k]) +
                          " but the state sent id " + std::to_string(expectedIds[k]) +
                          " there; forces must use the state's ids in the state's order");
  checkLength(f.fx.size(), f.ids.size(), msg, "fx", from);
  checkLength(f.fy.size(), f.ids.size(), msg, "fy", from);
  checkFinite(f.fx, f.ids, msg, "fx", from);
  checkFinite(f.fy, f.ids, msg, "fy", from);
  if (!std::isfinite(f.reactionX) || !std::isfinite(f.reactionY))
    throw CouplingError(std::string(msg) + " from the " + from +
                        ": 'reaction_x'/'reaction_y' must be finite");
}

}  // namespace sphdem::coupling
