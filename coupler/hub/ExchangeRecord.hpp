#pragma once
// coupling.h5: what crossed the interface, one row per window (/windows/<column>), and
// optionally every message in full (/messages/wNNNNNN/...) for replay. The columns:
//   window, time [s], interface_particles, force_x, force_y [N] (sum over the interface),
//   residual [N] (third law), fluid_/solid_compute_s, fluid_/solid_wait_s, coupler_relay_s [s],
//   iterations (of the accepted window; 1 in an explicit scheme), displacement_residual [m] and
//   force_residual [N] (|r| of the accepted iteration; NaN in an explicit scheme).
// Attributes of /windows: the schedule, case_hash, scheme, and at the end largest_residual and
// each side's compute/wait totals.
#include <memory>
#include <string>

#include "WindowRecord.hpp"

namespace sphdem::output {
class SeriesWriter;
}

namespace sphdem::coupling {

class ExchangeRecord {
 public:
  /// resumeAtWindow > 0 (a restart): continue the existing record, keeping its first
  /// resumeAtWindow windows.
  ExchangeRecord(const std::string& path, bool recordMessages, std::uint64_t resumeAtWindow = 0);
  ~ExchangeRecord();
  void append(const WindowRecord& w, const InterfaceState& s, const InterfaceForces& f);
  /// Writes the rows kept in memory (output::SeriesWriter writes them in blocks).
  void flush();
  /// Every message is kept in full (/messages), not only the per-window row.
  bool recordsMessages() const { return recordMessages_; }
  void setAttribute(const std::string& name, double value);
  void setAttribute(const std::string& name, const std::string& value);

 private:
  std::unique_ptr<output::SeriesWriter> series_;
  bool recordMessages_;
};

}  // namespace sphdem::coupling
