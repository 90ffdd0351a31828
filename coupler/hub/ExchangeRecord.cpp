#include "ExchangeRecord.hpp"

#include <cstdio>

#include "common/output/SeriesWriter.hpp"

namespace sphdem::coupling {

namespace {
std::unique_ptr<output::SeriesWriter> openSeries(const std::string& path, std::uint64_t resume) {
  std::vector<std::string> columns{"window", "time", "interface_particles", "force_x", "force_y",
                                   "residual", "fluid_compute_s", "fluid_wait_s",
                                   "solid_compute_s", "solid_wait_s", "coupler_relay_s",
                                   "iterations", "displacement_residual", "force_residual"};
  if (resume == 0) return std::make_unique<output::SeriesWriter>(path, "windows", columns);
  return std::make_unique<output::SeriesWriter>(
      path, "windows", columns, output::SeriesWriter::Resume{static_cast<std::size_t>(resume)});
}
}  // namespace

ExchangeRecord::ExchangeRecord(const std::string& path, bool recordMessages,
                               std::uint64_t resumeAtWindow)
    : series_(openSeries(path, resumeAtWindow)), recordMessages_(recordMessages) {
  series_->setAttribute("record_messages", recordMessages ? 1.0 : 0.0);
}

ExchangeRecord::~ExchangeRecord() = default;

void ExchangeRecord::append(const WindowRecord& w, const InterfaceState& s,
                            const InterfaceForces& f) {
  series_->append({static_cast<double>(w.window), w.time,
                   static_cast<double>(w.interfaceParticles), w.forceX, w.forceY, w.residual,
                   w.fluidCompute, w.fluidWait, w.solidCompute, w.solidWait, w.relaySeconds,
                   static_cast<double>(w.iterations), w.displacementResidual, w.forceResidual});
  if (!recordMessages_) return;
  char name[32];
  std::snprintf(name, sizeof name, "/messages/w%06llu/", static_cast<unsigned long long>(w.window));
  std::string g = name;
  std::vector<long long> ids(s.ids.begin(), s.ids.end());
  series_->writeArray(g + "state/ids", ids);
  series_->writeArray(g + "state/x", s.x);
  series_->writeArray(g + "state/y", s.y);
  series_->writeArray(g + "state/vx", s.vx);
  series_->writeArray(g + "state/vy", s.vy);
  series_->writeArray(g + "state/radius", s.radius);
  series_->writeArray(g + "forces/fx", f.fx);
  series_->writeArray(g + "forces/fy", f.fy);
  series_->writeArray(g + "forces/reaction", std::vector<double>{f.reactionX, f.reactionY});
}

void ExchangeRecord::flush() { series_->flush(); }

void ExchangeRecord::setAttribute(const std::string& name, double value) {
  series_->setAttribute(name, value);
}
void ExchangeRecord::setAttribute(const std::string& name, const std::string& value) {
  series_->setAttribute(name, value);
}

}  // namespace sphdem::coupling
