#include "common/output/FrameWriter.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "common/Error.hpp"
#include "common/output/DiskSpace.hpp"

namespace sphdem::output {
namespace {

std::string frameName(int index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", index);
  return buf;
}

hid_t memTypeOf(FieldType t) {
  return t == FieldType::Real ? H5T_NATIVE_DOUBLE
         : t == FieldType::Int64 ? H5T_NATIVE_INT64
                                 : H5T_NATIVE_INT32;
}
hid_t fileTypeOf(FieldType t) {
  return t == FieldType::Real ? H5T_IEEE_F64LE
         : t == FieldType::Int64 ? H5T_STD_I64LE
                                 : H5T_STD_I32LE;
}
std::size_t bytesOf(FieldType t) { return t == FieldType::Int32 ? 4 : 8; }

/// Two independent 64-bit hashes of the bytes (multiply-xorshift over 8-byte words): a false
/// "unchanged" needs both to collide, about 2^-128 for data that is not built to collide.
std::pair<std::uint64_t, std::uint64_t> hash128(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h1 = 0x9E3779B97F4A7C15ull ^ bytes, h2 = 0xC2B2AE3D27D4EB4Full + bytes;
  auto mix = [](std::uint64_t x) {
    x ^= x >> 31;
    x *= 0x7FB5D329728EA185ull;
    x ^= x >> 27;
    x *= 0x81DADEF4BC2DD44Dull;
    return x ^ (x >> 33);
  };
  std::size_t k = 0;
  for (; k + 8 <= bytes; k += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + k, 8);
    h1 = (h1 ^ mix(w)) * 0x100000001B3ull;
    h2 = mix(h2 + w + 0x632BE59BD9B4E019ull);
  }
  std::uint64_t tail = 0;
  if (bytes > k) std::memcpy(&tail, p + k, bytes - k);  // an empty span's data() may be null
  h1 = mix(h1 ^ mix(tail));
  h2 = mix(h2 + tail);
  return {h1, h2};
}

void writeScalarAttribute(hid_t obj, const std::string& name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(space);
}

void writeIntAttribute(hid_t obj, const std::string& name, long long value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_LLONG, &value);
  H5Aclose(a);
  H5Sclose(space);
}

void writeStringAttribute(hid_t obj, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

long long readIntAttribute(hid_t obj, const char* name, long long otherwise) {
  if (H5Aexists(obj, name) <= 0) return otherwise;
  long long v = otherwise;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  H5Aread(a, H5T_NATIVE_LLONG, &v);
  H5Aclose(a);
  return v;
}

/// Creates the groups on the way to `path` (relative to `loc`) that do not exist yet.
void ensureGroups(hid_t loc, const std::string& path) {
  for (std::size_t k = path.find('/'); k != std::string::npos; k = path.find('/', k + 1)) {
    const std::string g = path.substr(0, k);
    if (H5Lexists(loc, g.c_str(), H5P_DEFAULT) > 0) continue;
    hid_t id = H5Gcreate2(loc, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (id >= 0) H5Gclose(id);
  }
}

/// Shortest text that reads back as the same double (both sides of a coupled run write the
/// same window times, so ParaView sees one set of time steps).
std::string exact(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

FrameWriter::FrameWriter(std::string h5Path, OutputSpec spec, FrameWriterOptions options)
    : spec_(std::move(spec)), options_(options), h5Path_(std::move(h5Path)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by our exceptions
  // Each chunked dataset gets a B-tree node of 2k entries for its chunk index; at the default
  // k = 32 that is ~2.6 KiB, more than a solid's small per-frame datasets compress by (the
  // gate's solid.h5 grew from 8.1 to 8.4 MB with gzip). Our datasets have a few chunks each.
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_istore_k(fcpl, 2);
  file_ = H5Fcreate(h5Path_.c_str(), H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  H5Pclose(fcpl);
  if (file_ < 0)
    throw IoError(h5Path_ + ": cannot create the output file (does the directory exist and is "
                  "it writable?)");
  for (const char* g : {"/frames", "/metadata", "/topology"}) {
    hid_t id = H5Gcreate2(file_, g, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(id);
  }
  hid_t meta = H5Gopen2(file_, "/metadata", H5P_DEFAULT);
  writeStringAttribute(meta, "program", spec_.program());
  writeStringAttribute(meta, "output_reference",
                       spec_.program() + " --output-reference prints what every dataset holds");
  H5Gclose(meta);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  frameBytes_ = fileBytes();
  writeXdmf();
}

void disableHdf5ExitCleanup() { H5dont_atexit(); }

std::uintmax_t FrameWriter::fileBytes() const {
  hsize_t size = 0;
  return file_ >= 0 && H5Fget_filesize(file_, &size) >= 0 ? static_cast<std::uintmax_t>(size) : 0;
}

FrameWriter::FrameWriter(std::string h5Path, OutputSpec spec, Resume resume,
                         FrameWriterOptions options)
    : spec_(std::move(spec)), options_(options), h5Path_(std::move(h5Path)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fopen(h5Path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0)
    throw IoError(h5Path_ + ": cannot reopen the output file to continue it (missing, or "
                  "damaged by the interruption?)");
  for (int k = 0; k < resume.keepFrames; ++k) frames_.push_back(readFrameInfo(k));
  // Frames past the checkpoint were written by the interrupted run: the restart writes them
  // anew. A dataset they shared with a kept frame (a hard link) stays with the kept frame.
  for (int k = resume.keepFrames;; ++k) {
    const std::string path = "/frames/" + frameName(k);
    if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) <= 0) break;
    if (H5Ldelete(file_, path.c_str(), H5P_DEFAULT) < 0)
      throw IoError(h5Path_ + ": cannot remove " + path + " (written after the checkpoint)");
  }
  frameCount_ = resume.keepFrames;
  if (frameCount_ > 0) rememberStored(frameCount_ - 1);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  frameBytes_ = frameCount_ > 0 ? fileBytes() / static_cast<std::uintmax_t>(frameCount_) : fileBytes();
  writeXdmf();
}

FrameWriter::FrameInfo FrameWriter::readFrameInfo(int index) {
  const std::string frame = "/frames/" + frameName(index);
  hid_t g = H5Gopen2(file_, frame.c_str(), H5P_DEFAULT);
  if (g < 0)
    throw IoError(h5Path_ + ": has no frame " + frame + " to keep (the checkpoint expects " +
                  "at least " + std::to_string(index + 1) + " frames)");
  FrameInfo info{};
  if (H5Aexists(g, "time") > 0) {
    hid_t a = H5Aopen(g, "time", H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_DOUBLE, &info.time);
    H5Aclose(a);
  }
  info.blocks.resize(spec_.blocks().size());
  for (std::size_t b = 0; b < spec_.blocks().size(); ++b) {
    const BlockSpec& bs = spec_.blocks()[b];
    BlockInfo& bi = info.blocks[b];
    for (const FieldSpec& f : bs.fields) {
      const std::string rel = bs.datasetPath(f);
      if (H5Lexists(g, rel.substr(0, rel.find('/')).c_str(), H5P_DEFAULT) <= 0 ||
          H5Lexists(g, rel.c_str(), H5P_DEFAULT) <= 0)
        continue;
      hid_t ds = H5Dopen2(g, rel.c_str(), H5P_DEFAULT);
      if (ds < 0) continue;
      const long long origin = readIntAttribute(ds, "frame", index);
      hid_t space = H5Dget_space(ds);
      hsize_t dims[2] = {0, 1};
      H5Sget_simple_extent_dims(space, dims, nullptr);
      H5Sclose(space);
      H5Dclose(ds);
      bi.present = true;
      bi.source[f.name] = "/frames/" + frameName(static_cast<int>(origin)) + "/" + rel;
      if (f.name == "position" || f.name == bs.connectivity)
        bi.count = static_cast<std::size_t>(dims[0]);
    }
    if (!bs.isLines() && bi.count > 0) vertexTopology(bi.count);
  }
  H5Gclose(g);
  return info;
}

void FrameWriter::rememberStored(int index) {
  // The hashes of the last kept frame, so the frames after the restart are linked to it as
  // they would have been without the interruption.
  const std::string frame = "/frames/" + frameName(index) + "/";
  std::vector<unsigned char> bytes;
  for (std::size_t b = 0; b < spec_.blocks().size(); ++b) {
    const BlockSpec& bs = spec_.blocks()[b];
    for (const FieldSpec& f : bs.fields) {
      const auto it = frames_[static_cast<std::size_t>(index)].blocks[b].source.find(f.name);
      if (it == frames_[static_cast<std::size_t>(index)].blocks[b].source.end()) continue;
      hid_t ds = H5Dopen2(file_, (frame + bs.datasetPath(f)).c_str(), H5P_DEFAULT);
      if (ds < 0) continue;
      hid_t space = H5Dget_space(ds);
      hsize_t dims[2] = {0, 1};
      const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
      H5Sclose(space);
      const std::size_t rows = dims[0], cols = rank == 2 ? dims[1] : 1;
      bytes.resize(rows * cols * bytesOf(f.type));
      if (rows > 0) H5Dread(ds, memTypeOf(f.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
      H5Dclose(ds);
      const auto [h1, h2] = hash128(bytes.data(), bytes.size());
      last_[bs.datasetPath(f)] = {h1, h2, rows, static_cast<int>(cols), it->second};
    }
  }
}

FrameWriter::~FrameWriter() {
  if (group_ >= 0) H5Gclose(group_);
  if (file_ >= 0) H5Fclose(file_);
}

std::string FrameWriter::xmfPath() const {
  return std::filesystem::path(h5Path_).replace_extension(".xmf").string();
}

void FrameWriter::setMetadata(const std::string& key, const std::string& value) {
  if (!spec_.metadataKey(key))
    throw std::logic_error(h5Path_ + ": metadata '" + key + "' is not declared in " +
                           spec_.program() + "'s output reference");
  hid_t g = H5Gopen2(file_, "/metadata", H5P_DEFAULT);
  if (H5Aexists(g, key.c_str()) > 0) H5Adelete(g, key.c_str());
  writeStringAttribute(g, key, value);
  H5Gclose(g);
}

void FrameWriter::setMetadata(const std::string& key, double value) {
  if (!spec_.metadataKey(key))
    throw std::logic_error(h5Path_ + ": metadata '" + key + "' is not declared in " +
                           spec_.program() + "'s output reference");
  hid_t g = H5Gopen2(file_, "/metadata", H5P_DEFAULT);
  if (H5Aexists(g, key.c_str()) > 0) H5Adelete(g, key.c_str());
  writeScalarAttribute(g, key, value);
  H5Gclose(g);
}

std::size_t FrameWriter::blockIndex(const std::string& name) const {
  for (std::size_t b = 0; b < spec_.blocks().size(); ++b)
    if (spec_.blocks()[b].name == name) return b;
  throw std::logic_error(h5Path_ + ": block '" + name + "' is not declared in " +
                         spec_.program() + "'s output reference");
}

void FrameWriter::beginFrame(double time, long long step) {
  assert(!inFrame_);
  std::string path = "/frames/" + frameName(frameCount_);
  // Room for this frame (twice the largest so far) and its XDMF, or a clear error now, with
  // the file as complete as it was after the last frame.
  requireFreeSpace(h5Path_, 2 * frameBytes_ + 64 * 1024 * (frames_.size() + 1),
                   "frame " + std::to_string(frameCount_) + " (t = " + exact(time) + " s)");
  frameStartBytes_ = fileBytes();
  group_ = H5Gcreate2(file_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (group_ < 0) throw IoError(h5Path_ + ": cannot create group " + path);
  writeScalarAttribute(group_, "time", time);
  writeScalarAttribute(group_, "step", static_cast<double>(step));
  current_ = FrameInfo{time, std::vector<BlockInfo>(spec_.blocks().size())};
  selected_ = 0;
  while (selected_ < spec_.blocks().size() && spec_.blocks()[selected_].isLines()) ++selected_;
  inFrame_ = true;
}

void FrameWriter::block(const std::string& name) {
  assert(inFrame_);
  selected_ = blockIndex(name);
  if (spec_.blocks()[selected_].isLines())
    throw std::logic_error(h5Path_ + ": block '" + name + "' holds line cells; select its " +
                           "particle block and call bonds()");
}

void FrameWriter::write(std::size_t b, const std::string& field, FieldType type,
                        const void* data, std::size_t rows, int cols) {
  assert(inFrame_);
  const BlockSpec& bs = spec_.blocks()[b];
  const FieldSpec* f = bs.field(field);
  if (!f)
    throw std::logic_error(h5Path_ + ": field '" + field + "' of block '" + bs.name +
                           "' is not declared in " + spec_.program() +
                           "'s output reference (declare it beside the others)");
  if (f->type != type || f->components != cols)
    throw std::logic_error(h5Path_ + ": field '" + field + "' of block '" + bs.name +
                           "' written with another type or number of components than declared");
  BlockInfo& bi = current_.blocks[b];
  if (bi.source.count(field))
    throw std::logic_error(h5Path_ + ": field '" + field + "' written twice in one frame");
  const bool defines = field == "position" || field == bs.connectivity;
  if (defines) bi.count = rows;
  else if (bi.present && rows != bi.count)
    throw std::logic_error(h5Path_ + ": field '" + field + "' of block '" + bs.name + "' has " +
                           std::to_string(rows) + " rows, the block " + std::to_string(bi.count));
  bi.present = true;

  const std::string rel = bs.datasetPath(*f);
  const std::size_t bytes = rows * static_cast<std::size_t>(cols) * bytesOf(type);
  const auto [h1, h2] = hash128(data, bytes);
  const std::string here = "/frames/" + frameName(frameCount_) + "/" + rel;
  ensureGroups(group_, rel);
  auto it = last_.find(rel);
  if (it != last_.end() && it->second.h1 == h1 && it->second.h2 == h2 &&
      it->second.rows == rows && it->second.cols == cols) {
    // Unchanged since the frame before: link to the dataset written then.
    if (H5Lcreate_hard(file_, it->second.path.c_str(), group_, rel.c_str(), H5P_DEFAULT,
                       H5P_DEFAULT) < 0)
      throw IoError(h5Path_ + ": cannot link " + here + " to " + it->second.path);
    bi.source[field] = it->second.path;
    ++linked_;
    return;
  }

  hsize_t dims[2] = {rows, static_cast<hsize_t>(cols)};
  hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (options_.compress && rows > 0) {
    // Chunks of about 256 KiB: whole-array reads stay fast, and the filters see enough data.
    const std::size_t rowBytes = static_cast<std::size_t>(cols) * bytesOf(type);
    hsize_t chunk[2] = {std::clamp<hsize_t>(262144 / rowBytes, 1, rows),
                        static_cast<hsize_t>(cols)};
    H5Pset_chunk(dcpl, cols == 1 ? 1 : 2, chunk);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, static_cast<unsigned>(options_.level));
  }
  hid_t ds = H5Dcreate2(group_, rel.c_str(), fileTypeOf(type), space, H5P_DEFAULT, dcpl,
                        H5P_DEFAULT);
  H5Pclose(dcpl);
  if (ds < 0) {
    H5Sclose(space);
    throw IoError(h5Path_ + ": cannot create dataset " + here);
  }
  herr_t rc = rows == 0 ? 0 : H5Dwrite(ds, memTypeOf(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  writeStringAttribute(ds, "units", f->unit);
  writeStringAttribute(ds, "description", f->meaning);
  if (!f->codes.empty()) writeStringAttribute(ds, "codes", f->codesText());
  writeIntAttribute(ds, "frame", frameCount_);
  H5Dclose(ds);
  H5Sclose(space);
  if (rc < 0) throw IoError(h5Path_ + ": cannot write dataset " + here + " (disk full?)");
  last_[rel] = {h1, h2, rows, cols, here};
  bi.source[field] = here;
  ++written_;
}

void FrameWriter::positions(std::span<const double> x, std::span<const double> y) {
  assert(x.size() == y.size());
  xyz_.assign(3 * x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    xyz_[3 * i] = x[i];
    xyz_[3 * i + 1] = y[i];
  }
  write(selected_, "position", FieldType::Real, xyz_.data(), x.size(), 3);
}

void FrameWriter::scalar(const std::string& name, std::span<const double> v) {
  write(selected_, name, FieldType::Real, v.data(), v.size(), 1);
}
void FrameWriter::scalar(const std::string& name, std::span<const std::int64_t> v) {
  write(selected_, name, FieldType::Int64, v.data(), v.size(), 1);
}
void FrameWriter::scalar(const std::string& name, std::span<const std::int32_t> v) {
  write(selected_, name, FieldType::Int32, v.data(), v.size(), 1);
}

void FrameWriter::vector(const std::string& name, std::span<const double> x,
                         std::span<const double> y) {
  assert(x.size() == y.size());
  xyz_.assign(3 * x.size(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    xyz_[3 * i] = x[i];
    xyz_[3 * i + 1] = y[i];
  }
  write(selected_, name, FieldType::Real, xyz_.data(), x.size(), 3);
}

namespace {
std::size_t linesOf(const OutputSpec& spec, std::size_t points, const std::string& file) {
  const BlockSpec* lines = spec.linesOver(spec.blocks()[points].name);
  if (!lines)
    throw std::logic_error(file + ": block '" + spec.blocks()[points].name +
                           "' has no line block declared over it");
  return static_cast<std::size_t>(lines - &spec.blocks()[0]);
}
}  // namespace

void FrameWriter::bonds(std::span<const std::int32_t> i, std::span<const std::int32_t> j) {
  assert(i.size() == j.size());
  const std::size_t b = linesOf(spec_, selected_, h5Path_);
  std::vector<std::int32_t> ij(2 * i.size());
  for (std::size_t k = 0; k < i.size(); ++k) {
    ij[2 * k] = i[k];
    ij[2 * k + 1] = j[k];
  }
  write(b, spec_.blocks()[b].connectivity, FieldType::Int32, ij.data(), i.size(), 2);
}

void FrameWriter::bondScalar(const std::string& name, std::span<const double> v) {
  write(linesOf(spec_, selected_, h5Path_), name, FieldType::Real, v.data(), v.size(), 1);
}
void FrameWriter::bondScalar(const std::string& name, std::span<const std::int32_t> v) {
  write(linesOf(spec_, selected_, h5Path_), name, FieldType::Int32, v.data(), v.size(), 1);
}

std::string FrameWriter::vertexTopology(std::size_t n) {
  auto it = vertices_.find(n);
  if (it != vertices_.end()) return it->second;
  // One vertex cell per particle: the indices 0..n-1, once per particle count. (A Polyvertex
  // topology without them gives ParaView's Xdmf3 reader points and no cells.)
  const std::string path = "/topology/vertices_" + std::to_string(n);
  if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) <= 0) {
    std::vector<std::int32_t> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    hsize_t dims[1] = {n};
    hid_t space = H5Screate_simple(1, dims, nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (options_.compress) {
      hsize_t chunk[1] = {std::clamp<hsize_t>(65536, 1, n)};
      H5Pset_chunk(dcpl, 1, chunk);
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, static_cast<unsigned>(options_.level));
    }
    hid_t ds = H5Dcreate2(file_, path.c_str(), H5T_STD_I32LE, space, H5P_DEFAULT, dcpl,
                          H5P_DEFAULT);
    H5Pclose(dcpl);
    if (ds < 0) {
      H5Sclose(space);
      throw IoError(h5Path_ + ": cannot create dataset " + path);
    }
    herr_t rc = H5Dwrite(ds, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, idx.data());
    writeStringAttribute(ds, "units", "1");
    writeStringAttribute(ds, "description",
                         "Vertex-cell connectivity for ParaView: one cell per particle, "
                         "indices 0.." + std::to_string(n - 1));
    H5Dclose(ds);
    H5Sclose(space);
    if (rc < 0) throw IoError(h5Path_ + ": cannot write dataset " + path + " (disk full?)");
  }
  return vertices_[n] = path;
}

void FrameWriter::endFrame() {
  assert(inFrame_);
  for (std::size_t b = 0; b < spec_.blocks().size(); ++b) {
    const BlockSpec& bs = spec_.blocks()[b];
    for (const FieldSpec& f : bs.fields)
      if (!current_.blocks[b].source.count(f.name))
        throw std::logic_error(h5Path_ + ": frame " + std::to_string(frameCount_) +
                               " has no field '" + f.name + "' in block '" + bs.name +
                               "', which " + spec_.program() + "'s output reference declares");
    if (!bs.isLines() && current_.blocks[b].count > 0) vertexTopology(current_.blocks[b].count);
  }
  H5Gclose(group_);
  group_ = -1;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    throw IoError(h5Path_ + ": flush failed (" + std::strerror(errno) + ")");
  const std::uintmax_t now = fileBytes();
  if (now > frameStartBytes_) frameBytes_ = std::max(frameBytes_, now - frameStartBytes_);
  frames_.push_back(current_);
  ++frameCount_;
  inFrame_ = false;
  writeXdmf();
}

void FrameWriter::writeXdmf() const {
  const std::string h5Name = std::filesystem::path(h5Path_).filename().string();
  auto item = [&](std::ostream& x, const std::string& path, std::size_t rows, int cols,
                  FieldType type) {
    x << "      <DataItem Dimensions=\"" << rows << (cols > 1 ? " " + std::to_string(cols) : "")
      << "\" NumberType=\"" << (type == FieldType::Real ? "Float" : "Int") << "\" Precision=\""
      << bytesOf(type) << "\" Format=\"HDF\">" << h5Name << ":" << path << "</DataItem>\n";
  };
  // One temporal collection per block: the legacy reader names the blocks after them.
  auto collection = [&](std::ostream& x, std::size_t b) {
    const BlockSpec& bs = spec_.blocks()[b];
    const std::size_t points = bs.isLines() ? static_cast<std::size_t>(
                                                  spec_.block(bs.pointsOf) - &spec_.blocks()[0])
                                            : b;
    x << "  <Grid Name=\"" << bs.name << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& f : frames_) {
      const BlockInfo& bi = f.blocks[b];
      const BlockInfo& pi = f.blocks[points];
      if (!bi.present || bi.count == 0 || pi.count == 0) continue;
      x << "   <Grid Name=\"" << bs.name << "\" GridType=\"Uniform\">\n    <Time Value=\""
        << exact(f.time) << "\"/>\n";
      if (bs.isLines()) {
        x << "    <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\""
          << bi.count << "\">\n";
        item(x, bi.source.at(bs.connectivity), bi.count, 2, FieldType::Int32);
      } else {
        x << "    <Topology TopologyType=\"Polyvertex\" NodesPerElement=\"1\" "
             "NumberOfElements=\"" << bi.count << "\">\n";
        item(x, vertices_.at(bi.count), bi.count, 1, FieldType::Int32);
      }
      x << "    </Topology>\n    <Geometry GeometryType=\"XYZ\">\n";
      item(x, pi.source.at("position"), pi.count, 3, FieldType::Real);
      x << "    </Geometry>\n";
      for (const FieldSpec& fs : bs.fields) {
        if (fs.name == "position" || fs.name == bs.connectivity) continue;
        x << "    <Attribute Name=\"" << fs.name << "\" AttributeType=\""
          << (fs.components == 3 ? "Vector" : "Scalar") << "\" Center=\""
          << (bs.isLines() ? "Cell" : "Node") << "\">\n";
        item(x, bi.source.at(fs.name), bi.count, fs.components, fs.type);
        x << "    </Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n";
  };
  auto hasFrames = [&](std::size_t b) {
    for (const auto& f : frames_)
      if (f.blocks[b].present && f.blocks[b].count > 0) return true;
    return false;
  };
  auto writeFile = [&](const std::string& path, const std::vector<std::size_t>& blocks) {
    // Written beside and renamed into place only when complete: a full disk leaves the last
    // good XDMF (it used to leave a file cut mid-element, or empty).
    const std::string tmp = path + ".tmp";
    std::ostringstream text;
    text << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
    for (std::size_t b : blocks) collection(text, b);
    text << " </Domain>\n</Xdmf>\n";
    const std::string bytes = text.str();
    requireFreeSpace(path, bytes.size(), "the XDMF file");
    {
      std::ofstream x(tmp, std::ios::trunc);
      x << bytes;
      x.flush();
      if (!x) {
        const int err = errno;
        x.close();
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        if (err == ENOSPC) requireFreeSpace(path, bytes.size(), "the XDMF file");
        throw IoError(tmp + ": cannot write the XDMF file (" + std::strerror(err) + ")");
      }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw IoError(path + ": cannot move the XDMF file into place: " + ec.message());
  };
  // All blocks in one file (named blocks in the legacy reader), and one file per block:
  // ParaView's default Xdmf3 reader merges a file's grids into one unnamed dataset.
  std::vector<std::size_t> all;
  const std::filesystem::path base(h5Path_);
  for (std::size_t b = 0; b < spec_.blocks().size(); ++b) {
    const std::string one =
        (base.parent_path() / (base.stem().string() + "_" + spec_.blocks()[b].name + ".xmf"))
            .string();
    if (hasFrames(b)) {
      all.push_back(b);
      writeFile(one, {b});
    } else {
      std::error_code ec;
      std::filesystem::remove(one, ec);  // a block with no particles yet: no file (or a stale one)
    }
  }
  writeFile(xmfPath(), all);
}

std::vector<double> readDataset(const std::string& h5Path, const std::string& dataset) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(h5Path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw IoError(h5Path + ": cannot open for reading");
  hid_t ds = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  if (ds < 0) {
    H5Fclose(f);
    throw IoError(h5Path + ": no dataset '" + dataset + "'");
  }
  hid_t space = H5Dget_space(ds);
  hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> out(static_cast<std::size_t>(n));
  herr_t rc = n > 0 ? H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(f);
  if (rc < 0) throw IoError(h5Path + ": cannot read dataset '" + dataset + "'");
  return out;
}

double readAttribute(const std::string& h5Path, const std::string& object,
                     const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(h5Path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw IoError(h5Path + ": cannot open for reading");
  hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) {
    H5Fclose(f);
    throw IoError(h5Path + ": no attribute '" + name + "' on '" + object + "'");
  }
  double v = 0;
  herr_t rc = H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Fclose(f);
  if (rc < 0) throw IoError(h5Path + ": cannot read attribute '" + name + "'");
  return v;
}

std::string readStringAttribute(const std::string& h5Path, const std::string& object,
                                const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(h5Path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw IoError(h5Path + ": cannot open for reading");
  hid_t a = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) {
    H5Fclose(f);
    throw IoError(h5Path + ": no attribute '" + name + "' on '" + object + "'");
  }
  hid_t type = H5Aget_type(a);
  std::string out;
  herr_t rc = -1;
  if (H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type)) {
    out.resize(H5Tget_size(type));
    rc = H5Aread(a, type, out.data());
    out.resize(std::strlen(out.c_str()));
  }
  H5Tclose(type);
  H5Aclose(a);
  H5Fclose(f);
  if (rc < 0) throw IoError(h5Path + ": attribute '" + name + "' on '" + object + "' is not text");
  return out;
}

}  // namespace sphdem::output
