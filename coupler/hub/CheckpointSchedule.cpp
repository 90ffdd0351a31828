#include "CheckpointSchedule.hpp"

#include <spdlog/spdlog.h>

#include "Checkpoints.hpp"
#include "WindowRecord.hpp"

namespace sphdem::coupling {

CheckpointSchedule::CheckpointSchedule(std::uint64_t every, std::uint64_t restartWindow,
                                       std::string directory, std::string caseHash,
                                       double startTime, double windowSize)
    : every_(every), restartWindow_(restartWindow), directory_(std::move(directory)),
      caseHash_(std::move(caseHash)), startTime_(startTime), windowSize_(windowSize) {}

bool CheckpointSchedule::due(std::uint64_t n) const {
  return every_ > 0 && n > 0 && n % every_ == 0 && n != restartWindow_;
}

void CheckpointSchedule::expect(std::uint64_t n, std::vector<Expected>& expected) {
  pending_.clear();
  if (!due(n)) return;
  for (Role r : ParticipantTable::kRoles) {
    pending_.push_back(expected.size());
    expected.push_back({r, v1::Envelope::kCheckpointDone,
                        "CheckpointDone of window " + std::to_string(n)});
  }
}

void CheckpointSchedule::commit(std::uint64_t n, const std::vector<Received>& received,
                                WindowRecorder& recorder) {
  if (!due(n)) return;
  for (std::size_t i : pending_) {
    const auto& d = received[i].envelope.checkpoint_done();
    if (d.window() != n)
      throw CouplingError("coupler: CheckpointDone from the " + printableId(received[i].from) +
                          " is for window " + std::to_string(d.window()) + ", expected " +
                          std::to_string(n));
  }
  // A restart keeps the record's first n rows: they must be in the file before `latest` says so.
  recorder.flush();
  CouplerCheckpoint c;
  c.window = n;
  c.time = startTime_ + static_cast<double>(n) * windowSize_;
  c.largestResidual = recorder.largestResidual();
  c.caseHash = caseHash_;
  writeCouplerCheckpoint(directory_, c);
  spdlog::info("checkpoint of window {} (t = {} s) written", n, c.time);
}

}  // namespace sphdem::coupling
