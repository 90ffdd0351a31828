#include "common/Progress.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

namespace sphdem {

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  long long t = static_cast<long long>(std::llround(s));
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%lldm%02llds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%llds", t);
  return buf;
}

Progress::Progress(std::string label, double endTime, double intervalSeconds)
    : label_(std::move(label)),
      endTime_(endTime),
      interval_(intervalSeconds),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double simTime, long long steps) {
  if (++calls_ % 16 != 0) return;
  auto now = std::chrono::steady_clock::now();
  double sinceLast = std::chrono::duration<double>(now - last_).count();
  if (sinceLast < interval_) return;
  double wall = std::chrono::duration<double>(now - start_).count();
  double rate = static_cast<double>(steps - lastSteps_) / sinceLast;
  double eta = simTime > 0 ? wall * (endTime_ - simTime) / simTime : NAN;
  spdlog::info("{}: t = {:.4g} / {:.4g} s ({:.0f}%), {:.0f} steps/s, elapsed {}, ETA {}", label_,
               simTime, endTime_, 100.0 * simTime / endTime_, rate, formatDuration(wall),
               formatDuration(eta));
  last_ = now;
  lastSteps_ = steps;
}

}  // namespace sphdem
