#pragma once
// coupling.h5: what crossed the interface, one row per window (/windows/<column>), and
// optionally every message in full (/messages/wNNNNNN/...) for replay.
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
