#pragma once
// Particle frames in one HDF5 file, with an XDMF (.xmf) file beside it that ParaView opens.
//
// Layout: /frames/NNNNNN/ holds, for frame NNNNNN, the attributes `time` [s] and `step`, the
// dataset `position` (N x 3, z = 0 in 2D), the particle fields (N or N x 3), and optionally
// `bonds` (M x 2 particle indices of this frame) with bond fields (M). /metadata holds attributes
// describing the run. After every frame the HDF5 file is flushed and the XDMF file rewritten
// (write-then-rename), so a run that is killed leaves every finished frame readable.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace sphdem::output {

class FrameWriter {
 public:
  /// Creates (truncates) `h5Path` and writes its XDMF beside it (same name, `.xmf`).
  /// Throws IoError naming the path if it cannot be created.
  explicit FrameWriter(std::string h5Path);
  /// Restart: reopens `h5Path` (written by this class), keeps its first `keepFrames` frames,
  /// removes any later ones (written after the checkpoint) and carries on numbering from there.
  /// Throws IoError if the file cannot be opened or has fewer frames.
  struct Resume {
    int keepFrames;
  };
  FrameWriter(std::string h5Path, Resume resume);
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Run metadata, as attributes of /metadata.
  void setMetadata(const std::string& key, const std::string& value);
  void setMetadata(const std::string& key, double value);

  /// Starts frame `index()`; then add fields, then endFrame().
  void beginFrame(double time, long long step);
  void positions(std::span<const double> x, std::span<const double> y);
  void scalar(const std::string& name, std::span<const double> values);
  void scalar(const std::string& name, std::span<const std::int64_t> values);
  void scalar(const std::string& name, std::span<const std::int32_t> values);
  void vector(const std::string& name, std::span<const double> x, std::span<const double> y);
  /// Bonds as pairs of particle indices (into this frame's arrays).
  void bonds(std::span<const std::int32_t> i, std::span<const std::int32_t> j);
  void bondScalar(const std::string& name, std::span<const double> values);
  void bondScalar(const std::string& name, std::span<const std::int32_t> values);
  /// Writes the frame's datasets to disk, flushes the file and rewrites the XDMF.
  void endFrame();

  int frameCount() const { return frameCount_; }
  const std::string& h5Path() const { return h5Path_; }
  std::string xmfPath() const;

 private:
  struct Field {
    std::string name;
    int components;  // 1 or 3
    int intBytes;  // 0 for doubles, else 4 or 8
    bool onBonds;
  };
  struct FrameInfo {
    double time;
    std::size_t particles;
    std::size_t bonds;
    std::vector<Field> fields;
  };
  void writeXdmf() const;
  FrameInfo readFrameInfo(int index) const;
  std::int64_t group_ = -1;
  std::int64_t file_ = -1;
  std::string h5Path_;
  std::vector<FrameInfo> frames_;
  FrameInfo current_{};
  bool inFrame_ = false;
  int frameCount_ = 0;
};

/// Reads a whole dataset as doubles (tests, restart, post-processing). Throws IoError.
std::vector<double> readDataset(const std::string& h5Path, const std::string& dataset);
/// Reads a numeric attribute of an object (group or dataset) of the file.
double readAttribute(const std::string& h5Path, const std::string& object, const std::string& name);

}  // namespace sphdem::output
