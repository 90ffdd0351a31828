#include "common/output/OutputSpec.hpp"

#include <stdexcept>

namespace sphdem::output {

std::string FieldSpec::codesText() const {
  std::string out = bitFlags ? "bits: " : "";
  for (std::size_t k = 0; k < codes.size(); ++k)
    out += (k ? ", " : "") + std::to_string(codes[k].value) + " " + codes[k].name;
  return out;
}

namespace {
BlockSpec& add(BlockSpec& b, FieldSpec f) {
  if (b.field(f.name))
    throw std::logic_error("output spec: block '" + b.name + "' declares '" + f.name + "' twice");
  b.fields.push_back(std::move(f));
  return b;
}
}  // namespace

BlockSpec& BlockSpec::real(std::string n, std::string unit, std::string about) {
  return add(*this, {std::move(n), FieldType::Real, 1, std::move(unit), std::move(about), {}});
}
BlockSpec& BlockSpec::vector(std::string n, std::string unit, std::string about) {
  return add(*this, {std::move(n), FieldType::Real, 3, std::move(unit), std::move(about), {}});
}
BlockSpec& BlockSpec::int32(std::string n, std::string unit, std::string about,
                            std::vector<Code> codes, bool bitFlags) {
  return add(*this, {std::move(n), FieldType::Int32, 1, std::move(unit), std::move(about),
                     std::move(codes), bitFlags});
}
BlockSpec& BlockSpec::int64(std::string n, std::string unit, std::string about) {
  return add(*this, {std::move(n), FieldType::Int64, 1, std::move(unit), std::move(about), {}});
}

const FieldSpec* BlockSpec::field(const std::string& n) const {
  for (const auto& f : fields)
    if (f.name == n) return &f;
  return nullptr;
}

std::string BlockSpec::datasetPath(const FieldSpec& f) const {
  // The connectivity dataset is named as declared, without the prefix of the block's fields.
  const std::string leaf = f.name == connectivity ? f.name : prefix + f.name;
  return group.empty() ? leaf : group + "/" + leaf;
}

OutputSpec::OutputSpec(std::string program, std::string file, std::string meaning)
    : program_(std::move(program)), file_(std::move(file)), meaning_(std::move(meaning)) {
  // FrameWriter writes these two into every file.
  metadata("program", "", "The program that wrote the file");
  metadata("output_reference", "", "Where this reference comes from (`" + program_ +
                                       " --output-reference`)");
}

BlockSpec& OutputSpec::particles(std::string name, std::string group, std::string meaning) {
  if (block(name)) throw std::logic_error("output spec: block '" + name + "' declared twice");
  BlockSpec& b = blocks_.emplace_back();
  b.name = std::move(name);
  b.group = std::move(group);
  b.meaning = std::move(meaning);
  return b.vector("position", "m", "Particle centre (x, y, z; z = 0 in 2D)");
}

BlockSpec& OutputSpec::lines(std::string name, std::string group, std::string prefix,
                             std::string pointsOf, std::string connectivity, std::string meaning) {
  if (block(name)) throw std::logic_error("output spec: block '" + name + "' declared twice");
  const BlockSpec* points = block(pointsOf);
  if (!points || points->isLines())
    throw std::logic_error("output spec: line block '" + name + "' over '" + pointsOf +
                           "', which is not a particle block declared before it");
  BlockSpec& b = blocks_.emplace_back();
  b.name = std::move(name);
  b.group = std::move(group);
  b.prefix = std::move(prefix);
  b.pointsOf = std::move(pointsOf);
  b.meaning = std::move(meaning);
  b.connectivity = connectivity;
  return add(b, {std::move(connectivity), FieldType::Int32, 2, "1",
                 "The two particles each line cell joins: indices into block '" + b.pointsOf +
                     "' of the same frame",
                 {}});
}

OutputSpec& OutputSpec::metadata(std::string key, std::string unit, std::string meaning) {
  metadata_.push_back({std::move(key), std::move(unit), std::move(meaning)});
  return *this;
}

const BlockSpec* OutputSpec::block(const std::string& name) const {
  for (const auto& b : blocks_)
    if (b.name == name) return &b;
  return nullptr;
}

const BlockSpec* OutputSpec::linesOver(const std::string& points) const {
  for (const auto& b : blocks_)
    if (b.pointsOf == points) return &b;
  return nullptr;
}

const MetadataSpec* OutputSpec::metadataKey(const std::string& key) const {
  for (const auto& m : metadata_)
    if (m.key == key) return &m;
  return nullptr;
}

namespace {
std::string typeText(const FieldSpec& f, bool lines) {
  const std::string t = f.type == FieldType::Real    ? "float64"
                        : f.type == FieldType::Int32 ? "int32"
                                                     : "int64";
  const std::string rows = lines ? "M" : "N";
  return t + " " + (f.components == 1 ? rows : rows + "×" + std::to_string(f.components));
}
std::string cell(std::string s) {
  for (std::size_t k = 0; (k = s.find('|', k)) != std::string::npos; k += 2) s.replace(k, 1, "\\|");
  return s;
}
}  // namespace

std::string OutputSpec::markdown() const {
  const std::string stem = file_.substr(0, file_.rfind('.'));
  std::string o = "### `" + file_ + "` (" + program_ + ")\n\n" + meaning_ + "\n\n";
  o += "Frame k is the group `/frames/NNNNNN/` (k with six digits) with the attributes `time` "
       "[s] and `step`. Beside it, `" + stem + ".xmf` lists every frame for ParaView (a temporal "
       "collection per block, named after it: the legacy XDMF reader shows named blocks) and `" +
       stem + "_<block>.xmf` each block alone (ParaView's default Xdmf3 reader merges a file's "
       "grids into one unnamed dataset). Each particle is a vertex cell, each bond a line cell. "
       "Every dataset carries the attributes `units`, `description` and, for codes, "
       "`codes`. A dataset that is bitwise the same as in the frame before is not written "
       "again: the frame's group holds a hard link to the one written earlier (h5py reads it "
       "as usual) and the XDMF names the earlier path. `[output] compression` (default "
       "`\"gzip\"`) stores datasets chunked, with the shuffle and deflate filters.\n\n";
  for (const auto& b : blocks_) {
    const std::string where = "/frames/NNNNNN/" + (b.group.empty() ? "" : b.group + "/");
    o += "#### Block `" + b.name + "`: " +
         (b.isLines() ? "line cells over block `" + b.pointsOf + "`"
                      : std::string("particles, one vertex cell each")) +
         ", datasets `" + where + (b.prefix.empty() ? "" : b.prefix) + "*`\n\n" + b.meaning +
         "\n\n| dataset | type | unit | description |\n|---|---|---|---|\n";
    for (const auto& f : b.fields) {
      std::string desc = f.meaning;
      if (!f.codes.empty()) {
        desc += f.bitFlags ? ". Bits (they add up): " : ". Codes: ";
        for (std::size_t k = 0; k < f.codes.size(); ++k)
          desc += (k ? "; " : "") + std::string("`") + std::to_string(f.codes[k].value) +
                  "` " + f.codes[k].name + " (" + f.codes[k].meaning + ")";
      }
      o += "| `" + b.datasetPath(f) + "` | " + typeText(f, b.isLines()) + " | " + f.unit +
           " | " + cell(desc) + " |\n";
    }
    o += "\n";
  }
  if (!metadata_.empty()) {
    o += "#### Run metadata: attributes of `/metadata`\n\n| attribute | unit | description "
         "|\n|---|---|---|\n";
    for (const auto& m : metadata_)
      o += "| `" + m.key + "` | " + (m.unit.empty() ? "text" : m.unit) + " | " + cell(m.meaning) +
           " |\n";
    o += "\n";
  }
  return o;
}

}  // namespace sphdem::output
