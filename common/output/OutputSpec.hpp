#pragma once
// The declared contents of a program's frame file: its blocks (what ParaView shows as named
// blocks), each block's fields with unit, meaning and the codes of enumerations and bit flags,
// and the run metadata. Declared once per program (fluid_sph/FluidOutput.cpp,
// solid_dem/output/SolidOutputSpec.cpp); the same declarations
//   - tell FrameWriter where each dataset goes and which `units` / `description` attributes it
//     carries (writing a field that is not declared, or leaving one out, is an error),
//   - give the XDMF its block names, topology and attribute centring,
//   - print the Markdown reference (`<program> --output-reference`),
// so the reference cannot drift from the files.
//
// Usage:
//   OutputSpec s("fluid_sph", "fluid.h5", "Weakly compressible SPH particles");
//   s.particles("fluid", "fluid", "The water")
//       .vector("position", "m", "Particle centre (z = 0 in 2D)")
//       .int32("kind", "1", "Particle kind", {{0, "fluid", "..."}, {1, "boundary", "..."}});
//   s.lines("bonds", "", "bond_", "particles", "Parallel bonds").connectivity("bonds", "...");
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace sphdem::output {

enum class FieldType { Real, Int32, Int64 };

/// One value of an enumerated field, or one bit of a bit-flag field.
struct Code {
  std::int64_t value;
  std::string name;
  std::string meaning;
};

struct FieldSpec {
  std::string name;  ///< dataset name inside its block (without the block's prefix)
  FieldType type = FieldType::Real;
  int components = 1;  ///< 1, 2 (a line cell's two point indices) or 3 (x, y, z; z = 0 in 2D)
  std::string unit;    ///< UDUNITS-style; "1" for dimensionless numbers, counts and codes
  std::string meaning;
  std::vector<Code> codes;  ///< the values of an enumeration, or the bits of a flag field
  bool bitFlags = false;    ///< codes are bits that combine (value = sum of the set bits)
  /// "0 intact, 1 broken" or "bits: 1 clamped, 2 ...": the `codes` attribute and the reference.
  std::string codesText() const;
};

/// A named block: a set of particles (one vertex cell each) or a set of line cells (bonds)
/// joining the points of a particle block.
struct BlockSpec {
  std::string name;     ///< the block's name in ParaView (the XDMF grid name)
  std::string group;    ///< HDF5 group inside a frame ("" = the frame group itself)
  std::string prefix;   ///< prefix of its datasets' names inside the group ("bond_")
  std::string meaning;
  std::string pointsOf;      ///< empty for a particle block; else the particle block it joins
  std::string connectivity;  ///< a line block's (M x 2) dataset of point indices
  std::vector<FieldSpec> fields;  ///< a particle block's first field is "position"

  BlockSpec& real(std::string name, std::string unit, std::string meaning);
  BlockSpec& vector(std::string name, std::string unit, std::string meaning);
  BlockSpec& int32(std::string name, std::string unit, std::string meaning,
                   std::vector<Code> codes = {}, bool bitFlags = false);
  BlockSpec& int64(std::string name, std::string unit, std::string meaning);
  bool isLines() const { return !pointsOf.empty(); }
  const FieldSpec* field(const std::string& name) const;
  /// Path of a field's dataset relative to the frame group: group/prefix+name.
  std::string datasetPath(const FieldSpec& f) const;
};

struct MetadataSpec {
  std::string key;
  std::string unit;  ///< "" for text
  std::string meaning;
};

class OutputSpec {
 public:
  OutputSpec(std::string program, std::string file, std::string meaning);
  /// Declares a particle block; its first field, "position" [m], is declared here.
  BlockSpec& particles(std::string name, std::string group, std::string meaning);
  /// Declares a block of line cells over the particle block `pointsOf` (declared before), with
  /// its (M x 2) connectivity dataset `connectivity` (indices into that block's arrays).
  BlockSpec& lines(std::string name, std::string group, std::string prefix, std::string pointsOf,
                   std::string connectivity, std::string meaning);
  OutputSpec& metadata(std::string key, std::string unit, std::string meaning);

  const std::string& program() const { return program_; }
  const std::string& file() const { return file_; }
  const std::deque<BlockSpec>& blocks() const { return blocks_; }
  const std::vector<MetadataSpec>& metadataKeys() const { return metadata_; }
  const BlockSpec* block(const std::string& name) const;
  /// The line block over particle block `points`, or null.
  const BlockSpec* linesOver(const std::string& points) const;
  const MetadataSpec* metadataKey(const std::string& key) const;

  /// The Markdown reference: layout, blocks, fields (name, dataset, type, unit, meaning, codes).
  std::string markdown() const;

 private:
  std::string program_, file_, meaning_;
  std::deque<BlockSpec> blocks_;  // deque: a returned BlockSpec& stays valid
  std::vector<MetadataSpec> metadata_;
};

}  // namespace sphdem::output
