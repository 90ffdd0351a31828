#pragma once
// Particle frames in one HDF5 file, with an XDMF (.xmf) file beside it that ParaView opens with
// either of its XDMF readers (the default Xdmf3 reader and the legacy one).
//
// What goes where is declared in an OutputSpec (OutputSpec.hpp): named blocks of particles and
// of line cells (bonds), each field with its unit and meaning. Layout: /frames/NNNNNN/ holds,
// for frame NNNNNN, the attributes `time` [s] and `step`, and each block's datasets under the
// block's group: `position` (N x 3, z = 0 in 2D), the particle fields (N or N x 3), and for a
// line block its connectivity (M x 2 particle indices of this frame) and cell fields (M). Every
// dataset has the attributes `units`, `description`, `frame` (the frame that first wrote it)
// and, for codes, `codes`. /metadata holds the run's declared attributes.
//
// Written once: a dataset that is bitwise the same as the one at the same path in the frame
// before (walls, ids, kinds, bond connectivity; a bond state until a bond breaks) is not
// written again. The frame's group holds a hard link to the earlier dataset, so an HDF5 reader
// sees every frame complete, and the XDMF names the earlier path. The comparison is by a
// 128-bit hash of the bytes, shape and type.
//
// Particle blocks get one vertex cell per particle (Polyvertex with explicit connectivity
// 0..N-1, written once per particle count under /topology), so Surface, Points and Threshold
// work in ParaView; line blocks get Polyline cells of two nodes.
//
// After every frame the HDF5 file is flushed and the XDMF file rewritten (write-then-rename),
// so a run that is killed leaves every finished frame readable.
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/output/OutputSpec.hpp"

namespace sphdem::output {

struct FrameWriterOptions {
  /// Chunked datasets with the shuffle and deflate filters ([output] compression = "gzip").
  bool compress = true;
  int level = 4;  ///< deflate level, 1 (fast) to 9 (small)
};

class FrameWriter {
 public:
  /// Creates (truncates) `h5Path` and writes its XDMF beside it (same name, `.xmf`).
  /// Throws IoError naming the path if it cannot be created.
  FrameWriter(std::string h5Path, OutputSpec spec, FrameWriterOptions options = {});
  /// Restart: reopens `h5Path` (written by this class), keeps its first `keepFrames` frames,
  /// removes any later ones (written after the checkpoint) and carries on numbering from there.
  /// Throws IoError if the file cannot be opened or has fewer frames.
  struct Resume {
    int keepFrames;
  };
  FrameWriter(std::string h5Path, OutputSpec spec, Resume resume,
              FrameWriterOptions options = {});
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Run metadata, as attributes of /metadata; the key must be declared in the spec.
  void setMetadata(const std::string& key, const std::string& value);
  void setMetadata(const std::string& key, double value);

  /// Starts frame `frameCount()`; then fill every declared block, then endFrame().
  void beginFrame(double time, long long step);
  /// Selects the particle block that the calls below fill (at beginFrame: the first declared).
  void block(const std::string& name);
  void positions(std::span<const double> x, std::span<const double> y);
  void scalar(const std::string& name, std::span<const double> values);
  void scalar(const std::string& name, std::span<const std::int64_t> values);
  void scalar(const std::string& name, std::span<const std::int32_t> values);
  void vector(const std::string& name, std::span<const double> x, std::span<const double> y);
  /// The line block over the selected particle block: pairs of particle indices (into this
  /// frame's arrays of that block), then its cell fields.
  void bonds(std::span<const std::int32_t> i, std::span<const std::int32_t> j);
  void bondScalar(const std::string& name, std::span<const double> values);
  void bondScalar(const std::string& name, std::span<const std::int32_t> values);
  /// Writes the frame's datasets to disk, flushes the file and rewrites the XDMF. A declared
  /// field left out of the frame is an error (std::logic_error): the reference would lie.
  void endFrame();

  int frameCount() const { return frameCount_; }
  const std::string& h5Path() const { return h5Path_; }
  std::string xmfPath() const;
  const OutputSpec& spec() const { return spec_; }
  /// Datasets this writer created, and those it linked to an earlier frame's copy instead.
  std::size_t datasetsWritten() const { return written_; }
  std::size_t datasetsLinked() const { return linked_; }

 private:
  struct BlockInfo {
    std::size_t count = 0;                      // particles, or line cells
    bool present = false;                       // written in this frame
    std::map<std::string, std::string> source;  // field -> the dataset's path in the file
  };
  struct FrameInfo {
    double time = 0;
    std::vector<BlockInfo> blocks;  // in the spec's order
  };
  struct Stored {
    std::uint64_t h1 = 0, h2 = 0;
    std::size_t rows = 0;
    int cols = 0;
    std::string path;  // where it was written
  };
  std::size_t blockIndex(const std::string& name) const;
  void write(std::size_t block, const std::string& field, FieldType type, const void* data,
             std::size_t rows, int cols);
  std::string vertexTopology(std::size_t n);
  void writeXdmf() const;
  FrameInfo readFrameInfo(int index);
  void rememberStored(int index);

  OutputSpec spec_;
  FrameWriterOptions options_;
  std::int64_t group_ = -1;
  std::int64_t file_ = -1;
  std::string h5Path_;
  std::vector<FrameInfo> frames_;
  FrameInfo current_{};
  std::size_t selected_ = 0;  // the particle block being filled
  bool inFrame_ = false;
  int frameCount_ = 0;
  // Bytes the file grew by in its largest frame so far (or its size before the first): the
  // estimate of the next frame's, for requireFreeSpace (DiskSpace.hpp).
  std::uintmax_t frameBytes_ = 0, frameStartBytes_ = 0;
  std::uintmax_t fileBytes() const;
  std::map<std::string, Stored> last_;  // by path relative to the frame group
  std::map<std::size_t, std::string> vertices_;  // particle count -> /topology dataset
  std::size_t written_ = 0, linked_ = 0;
  std::vector<double> xyz_;  // scratch
};

/// Reads a whole dataset as doubles (tests, restart, post-processing). Throws IoError.
std::vector<double> readDataset(const std::string& h5Path, const std::string& dataset);
/// Reads a numeric attribute of an object (group or dataset) of the file.
double readAttribute(const std::string& h5Path, const std::string& object, const std::string& name);
/// Reads a string attribute of an object of the file. Throws IoError.
std::string readStringAttribute(const std::string& h5Path, const std::string& object,
                                const std::string& name);

}  // namespace sphdem::output
