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
  /// Coupled runs: frames fall only on coupling-window boundaries t_n, the times both sides
  /// reach exactly (each labels its frame with the participant's window time). Call at each
  /// window start t_n with the window length w: true once when a multiple of the interval lies
  /// in [t_n - w/2, t_n + w/2), i.e. the boundary nearest to it (ties go to the later one) is
  /// t_n. The end of the run, t_N, is the boundary of the multiples in [t_N - w/2, ...): those
  /// are the final frame's, which the loop writes after the last window.
  bool dueAtWindow(double windowStart, double window) {
    const double upTo = windowStart + 0.5 * window;
    if (!(next_ * interval_ < upTo)) return false;
    next_ = std::ceil(upTo / interval_);
    if (next_ * interval_ < upTo) next_ += 1.0;  // rounding in the division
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
