#pragma once
// A progress line for long runs: simulated time, steps per second and ETA, logged through spdlog
// at most once per `interval` seconds of wall time.
#include <chrono>
#include <string>

namespace sphdem {

class Progress {
 public:
  Progress(std::string label, double endTime, double intervalSeconds = 5.0);
  /// Call every step (cheap: reads the clock only every few calls).
  void update(double simTime, long long steps);
  /// Wall seconds since construction.
  double elapsed() const;

 private:
  std::string label_;
  double endTime_;
  double interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  long long lastSteps_ = 0;
  long long calls_ = 0;
};

/// "1h02m", "3m20s", "12s".
std::string formatDuration(double seconds);

}  // namespace sphdem
