#include "schemes/WindowInterface.hpp"

#include <bit>
#include <cstdio>
#include <unordered_map>

#include "Protocol.hpp"

namespace sphdem::coupling {

WindowInterface::WindowInterface(InterfaceState start, double windowSize)
    : start_(std::move(start)), windowSize_(windowSize) {
  fluidState_ = start_;
  forces_.ids = start_.ids;
  forces_.window = start_.window;
  forces_.time = start_.time;
}

acceleration::BlockLayout WindowInterface::displacementLayout() const {
  return acceleration::BlockLayout({{"displacement", 2 * particles()}});
}

acceleration::BlockLayout WindowInterface::displacementAndForceLayout() const {
  return acceleration::BlockLayout({{"displacement", 2 * particles()}, {"force", 2 * particles()}});
}

void WindowInterface::startDisplacement(std::span<double> d) const {
  const std::size_t n = particles();
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = start_.vx[k] * windowSize_;
    d[n + k] = start_.vy[k] * windowSize_;
  }
}

void WindowInterface::displacementOf(const InterfaceStateView& end, std::span<double> d,
                                     const std::string& from) const {
  const std::size_t n = particles();
  if (end.ids.size() != n || !std::equal(end.ids.begin(), end.ids.end(), start_.ids.begin()))
    throw CouplingError("InterfaceState of the window's end from the " + from + ": its " +
                        std::to_string(end.ids.size()) + " ids are not the " + std::to_string(n) +
                        " of the window's start in their order; the end state must be of the "
                        "window's interface particles");
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = end.x[k] - start_.x[k];
    d[n + k] = end.y[k] - start_.y[k];
  }
}

const InterfaceState& WindowInterface::fluidStateFor(std::span<const double> d) {
  const std::size_t n = particles();
  for (std::size_t k = 0; k < n; ++k) {
    fluidState_.vx[k] = d[k] / windowSize_;
    fluidState_.vy[k] = d[n + k] / windowSize_;
  }
  return fluidState_;
}

void WindowInterface::forceVector(const InterfaceForcesView& forces, std::span<double> f) {
  const std::size_t n = forces.ids.size();
  for (std::size_t k = 0; k < n; ++k) {
    f[k] = forces.fx[k];
    f[n + k] = forces.fy[k];
  }
}

const InterfaceForces& WindowInterface::forcesFor(std::span<const double> f) {
  const std::size_t n = particles();
  forces_.fx.assign(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n));
  forces_.fy.assign(f.begin() + static_cast<std::ptrdiff_t>(n), f.end());
  return forces_;
}

void WindowInterface::forcesFrom(const InterfaceForces& previous, std::span<double> f) const {
  const std::size_t n = particles();
  if (previous.ids == start_.ids) {
    for (std::size_t k = 0; k < n; ++k) {
      f[k] = previous.fx[k];
      f[n + k] = previous.fy[k];
    }
    return;
  }
  std::unordered_map<std::int64_t, std::size_t> at;
  for (std::size_t k = 0; k < previous.ids.size(); ++k) at.emplace(previous.ids[k], k);
  for (std::size_t k = 0; k < n; ++k) {
    const auto it = at.find(start_.ids[k]);
    f[k] = it == at.end() ? 0.0 : previous.fx[it->second];
    f[n + k] = it == at.end() ? 0.0 : previous.fy[it->second];
  }
}

void WindowInterface::checkSameStart(const InterfaceStateView& again, std::uint32_t iteration,
                                     const std::string& from) const {
  const std::string what = "InterfaceState from the " + from + " at the start of window " +
                           std::to_string(start_.window) + ", iteration " +
                           std::to_string(iteration);
  const std::string why = ": it did not load the state it saved at the window's start";
  if (again.ids.size() != start_.size() ||
      !std::equal(again.ids.begin(), again.ids.end(), start_.ids.begin()))
    throw CouplingError(what + ": other ids than iteration 0's" + why);
  struct Field {
    const char* name;
    const DoubleArray& now;
    const std::vector<double>& first;
  };
  const Field fields[] = {{"x", again.x, start_.x},    {"y", again.y, start_.y},
                          {"vx", again.vx, start_.vx}, {"vy", again.vy, start_.vy},
                          {"radius", again.radius, start_.radius}};
  for (const Field& f : fields)
    for (std::size_t k = 0; k < start_.size(); ++k)
      if (std::bit_cast<std::uint64_t>(f.now[k]) != std::bit_cast<std::uint64_t>(f.first[k])) {
        char values[96];
        std::snprintf(values, sizeof values, "%.17g, iteration 0 had %.17g", f.now[k], f.first[k]);
        throw CouplingError(what + ": field '" + f.name + "' of particle id " +
                            std::to_string(start_.ids[k]) + " is " + values + why);
      }
}

}  // namespace sphdem::coupling
