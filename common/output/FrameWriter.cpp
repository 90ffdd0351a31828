#include "common/output/FrameWriter.hpp"

#include <hdf5.h>

#include <cassert>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/Error.hpp"

namespace sphdem::output {
namespace {

std::string frameName(int index) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", index);
  return buf;
}

/// Writes a 1-D or 2-D dataset of `type` under `group`.
void writeDataset(hid_t group, const std::string& name, hid_t memType, const void* data,
                  hsize_t rows, hsize_t cols, const std::string& file) {
  hsize_t dims[2] = {rows, cols};
  hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  hid_t fileType = memType == H5T_NATIVE_DOUBLE  ? H5T_IEEE_F64LE
                   : memType == H5T_NATIVE_INT64 ? H5T_STD_I64LE
                                                 : H5T_STD_I32LE;
  hid_t ds = H5Dcreate2(group, name.c_str(), fileType, space, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT);
  if (ds < 0) {
    H5Sclose(space);
    throw IoError(file + ": cannot create dataset '" + name + "'");
  }
  herr_t rc = rows == 0 ? 0 : H5Dwrite(ds, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(ds);
  H5Sclose(space);
  if (rc < 0) throw IoError(file + ": cannot write dataset '" + name + "' (disk full?)");
}

void writeScalarAttribute(hid_t obj, const std::string& name, double value) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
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

}  // namespace

FrameWriter::FrameWriter(std::string h5Path) : h5Path_(std::move(h5Path)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by our exceptions
  file_ = H5Fcreate(h5Path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0)
    throw IoError(h5Path_ + ": cannot create the output file (does the directory exist and is "
                  "it writable?)");
  hid_t g = H5Gcreate2(file_, "/frames", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  g = H5Gcreate2(file_, "/metadata", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(g);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  writeXdmf();
}

FrameWriter::FrameWriter(std::string h5Path, Resume resume) : h5Path_(std::move(h5Path)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fopen(h5Path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0)
    throw IoError(h5Path_ + ": cannot reopen the output file to continue it (missing, or "
                  "damaged by the interruption?)");
  for (int k = 0; k < resume.keepFrames; ++k) frames_.push_back(readFrameInfo(k));
  // Frames past the checkpoint were written by the interrupted run: the restart writes them anew.
  for (int k = resume.keepFrames;; ++k) {
    const std::string path = "/frames/" + frameName(k);
    if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) <= 0) break;
    if (H5Ldelete(file_, path.c_str(), H5P_DEFAULT) < 0)
      throw IoError(h5Path_ + ": cannot remove " + path + " (written after the checkpoint)");
  }
  frameCount_ = resume.keepFrames;
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
  writeXdmf();
}

namespace {
struct FieldScan {
  hid_t group;
  std::vector<std::string> names;
};
herr_t collectName(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<FieldScan*>(data)->names.emplace_back(name);
  return 0;
}
}  // namespace

FrameWriter::FrameInfo FrameWriter::readFrameInfo(int index) const {
  const std::string path = "/frames/" + frameName(index);
  hid_t g = H5Gopen2(file_, path.c_str(), H5P_DEFAULT);
  if (g < 0)
    throw IoError(h5Path_ + ": has no frame " + path + " to keep (the checkpoint expects " +
                  "at least " + std::to_string(index + 1) + " frames)");
  FrameInfo info{};
  double t = 0;
  hid_t a = H5Aopen(g, "time", H5P_DEFAULT);
  if (a >= 0) {
    H5Aread(a, H5T_NATIVE_DOUBLE, &t);
    H5Aclose(a);
  }
  info.time = t;
  FieldScan scan{g, {}};
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, nullptr, collectName, &scan);
  for (const auto& name : scan.names) {
    hid_t ds = H5Dopen2(g, name.c_str(), H5P_DEFAULT);
    if (ds < 0) continue;
    hid_t space = H5Dget_space(ds);
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
    hid_t type = H5Dget_type(ds);
    const bool isInt = H5Tget_class(type) == H5T_INTEGER;
    const int bytes = static_cast<int>(H5Tget_size(type));
    H5Tclose(type);
    H5Sclose(space);
    H5Dclose(ds);
    const auto rows = static_cast<std::size_t>(dims[0]);
    if (name == "position") info.particles = rows;
    else if (name == "bonds") info.bonds = rows;
    else
      info.fields.push_back({name, rank == 2 ? static_cast<int>(dims[1]) : 1, isInt ? bytes : 0,
                             name.rfind("bond_", 0) == 0});
  }
  H5Gclose(g);
  return info;
}

FrameWriter::~FrameWriter() {
  if (group_ >= 0) H5Gclose(group_);
  if (file_ >= 0) H5Fclose(file_);
}

std::string FrameWriter::xmfPath() const {
  return std::filesystem::path(h5Path_).replace_extension(".xmf").string();
}

void FrameWriter::setMetadata(const std::string& key, const std::string& value) {
  hid_t g = H5Gopen2(file_, "/metadata", H5P_DEFAULT);
  if (H5Aexists(g, key.c_str()) > 0) H5Adelete(g, key.c_str());
  writeStringAttribute(g, key, value);
  H5Gclose(g);
}

void FrameWriter::setMetadata(const std::string& key, double value) {
  hid_t g = H5Gopen2(file_, "/metadata", H5P_DEFAULT);
  if (H5Aexists(g, key.c_str()) > 0) H5Adelete(g, key.c_str());
  writeScalarAttribute(g, key, value);
  H5Gclose(g);
}

void FrameWriter::beginFrame(double time, long long step) {
  assert(!inFrame_);
  std::string path = "/frames/" + frameName(frameCount_);
  group_ = H5Gcreate2(file_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (group_ < 0) throw IoError(h5Path_ + ": cannot create group " + path);
  writeScalarAttribute(group_, "time", time);
  writeScalarAttribute(group_, "step", static_cast<double>(step));
  current_ = FrameInfo{time, 0, 0, {}};
  inFrame_ = true;
}

void FrameWriter::positions(std::span<const double> x, std::span<const double> y) {
  assert(inFrame_ && x.size() == y.size());
  std::vector<double> xyz(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    xyz[3 * i] = x[i];
    xyz[3 * i + 1] = y[i];
    xyz[3 * i + 2] = 0.0;
  }
  writeDataset(group_, "position", H5T_NATIVE_DOUBLE, xyz.data(), x.size(), 3, h5Path_);
  current_.particles = x.size();
}

void FrameWriter::scalar(const std::string& name, std::span<const double> v) {
  writeDataset(group_, name, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1, h5Path_);
  current_.fields.push_back({name, 1, 0, false});
}
void FrameWriter::scalar(const std::string& name, std::span<const std::int64_t> v) {
  writeDataset(group_, name, H5T_NATIVE_INT64, v.data(), v.size(), 1, h5Path_);
  current_.fields.push_back({name, 1, 8, false});
}
void FrameWriter::scalar(const std::string& name, std::span<const std::int32_t> v) {
  writeDataset(group_, name, H5T_NATIVE_INT32, v.data(), v.size(), 1, h5Path_);
  current_.fields.push_back({name, 1, 4, false});
}

void FrameWriter::vector(const std::string& name, std::span<const double> x,
                         std::span<const double> y) {
  std::vector<double> xyz(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    xyz[3 * i] = x[i];
    xyz[3 * i + 1] = y[i];
  }
  writeDataset(group_, name, H5T_NATIVE_DOUBLE, xyz.data(), x.size(), 3, h5Path_);
  current_.fields.push_back({name, 3, 0, false});
}

void FrameWriter::bonds(std::span<const std::int32_t> i, std::span<const std::int32_t> j) {
  std::vector<std::int32_t> ij(2 * i.size());
  for (std::size_t k = 0; k < i.size(); ++k) {
    ij[2 * k] = i[k];
    ij[2 * k + 1] = j[k];
  }
  writeDataset(group_, "bonds", H5T_NATIVE_INT32, ij.data(), i.size(), 2, h5Path_);
  current_.bonds = i.size();
}

void FrameWriter::bondScalar(const std::string& name, std::span<const double> v) {
  writeDataset(group_, "bond_" + name, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1, h5Path_);
  current_.fields.push_back({"bond_" + name, 1, 0, true});
}
void FrameWriter::bondScalar(const std::string& name, std::span<const std::int32_t> v) {
  writeDataset(group_, "bond_" + name, H5T_NATIVE_INT32, v.data(), v.size(), 1, h5Path_);
  current_.fields.push_back({"bond_" + name, 1, 4, true});
}

void FrameWriter::endFrame() {
  assert(inFrame_);
  H5Gclose(group_);
  group_ = -1;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) throw IoError(h5Path_ + ": flush failed");
  frames_.push_back(current_);
  ++frameCount_;
  inFrame_ = false;
  writeXdmf();
}

void FrameWriter::writeXdmf() const {
  const std::string h5Name = std::filesystem::path(h5Path_).filename().string();
  std::string tmp = xmfPath() + ".tmp";
  {
    std::ofstream x(tmp);
    if (!x) throw IoError(tmp + ": cannot write the XDMF file");
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n";
    auto item = [&](const std::string& frame, const std::string& ds, std::size_t rows, int cols,
                    int intBytes) {
      x << "      <DataItem Dimensions=\"" << rows << (cols > 1 ? " " + std::to_string(cols) : "")
        << "\" NumberType=\"" << (intBytes ? "Int" : "Float") << "\" Precision=\""
        << (intBytes ? intBytes : 8) << "\" Format=\"HDF\">" << h5Name << ":/frames/"
        << frame << "/" << ds << "</DataItem>\n";
    };
    for (int pass = 0; pass < 2; ++pass) {
      bool bondPass = pass == 1;
      bool any = false;
      for (const auto& f : frames_) any = any || (bondPass ? f.bonds > 0 : f.particles > 0);
      if (!any) continue;
      x << "  <Grid Name=\"" << (bondPass ? "bonds" : "particles")
        << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
      for (std::size_t k = 0; k < frames_.size(); ++k) {
        const auto& f = frames_[k];
        if (bondPass && f.bonds == 0) continue;
        std::string frame = frameName(static_cast<int>(k));
        x << "   <Grid Name=\"f" << frame << "\">\n    <Time Value=\"" << f.time << "\"/>\n";
        if (bondPass) {
          x << "    <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\""
            << f.bonds << "\">\n";
          item(frame, "bonds", f.bonds, 2, 4);
        } else {
          x << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << f.particles
            << "\">\n";
        }
        x << "    </Topology>\n    <Geometry GeometryType=\"XYZ\">\n";
        item(frame, "position", f.particles, 3, 0);
        x << "    </Geometry>\n";
        for (const auto& fld : f.fields) {
          bool onThisGrid = bondPass ? fld.onBonds : !fld.onBonds;
          if (!onThisGrid) continue;
          x << "    <Attribute Name=\"" << fld.name << "\" AttributeType=\""
            << (fld.components == 3 ? "Vector" : "Scalar") << "\" Center=\""
            << (bondPass ? "Cell" : "Node") << "\">\n";
          item(frame, fld.name, bondPass ? f.bonds : f.particles, fld.components, fld.intBytes);
          x << "    </Attribute>\n";
        }
        x << "   </Grid>\n";
      }
      x << "  </Grid>\n";
    }
    x << " </Domain>\n</Xdmf>\n";
  }
  std::filesystem::rename(tmp, xmfPath());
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

}  // namespace sphdem::output
