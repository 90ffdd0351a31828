#pragma once
// When periodic work (frames, checkpoints, progress) is due, in simulated time. The loop asks;
// the physics never does.
#include <cmath>

namespace sphdem::output {

class PeriodicSchedule {
 public:
  /// Due at t = 0, interval, 2*interval, ...
  explicit PeriodicSchedule(double interval) : interval_(interval) {}
  /// True once for each multiple of the interval that `t` has reached (to within half a
  /// percent of the interval, so a step landing just short of a frame time still counts).
  bool due(double t) {
    if (t + 0.005 * interval_ < next_ * interval_) return false;
    next_ = std::floor(t / interval_ + 0.005) + 1.0;
    return true;
  }
  double interval() const { return interval_; }
  /// The schedule's position (the index of the next due multiple), for checkpoints.
  double next() const { return next_; }
  void resumeAt(double next) { next_ = next; }

 private:
  double interval_;
  double next_ = 0.0;
};

}  // namespace sphdem::output
