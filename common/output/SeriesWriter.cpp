#include "common/output/SeriesWriter.hpp"

#include <hdf5.h>

#include <stdexcept>

#include "common/Error.hpp"
#include "common/output/DiskSpace.hpp"

namespace sphdem::output {
namespace {

/// Creates the groups on the way to `path`'s parent.
void makeParents(hid_t file, const std::string& path) {
  for (std::size_t pos = path.find('/', 1); pos != std::string::npos;
       pos = path.find('/', pos + 1)) {
    std::string g = path.substr(0, pos);
    if (H5Lexists(file, g.c_str(), H5P_DEFAULT) <= 0) {
      hid_t id = H5Gcreate2(file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      H5Gclose(id);
    }
  }
}

void write1d(hid_t file, const std::string& path, hid_t memType, hid_t fileType,
             const void* data, std::size_t n, const std::string& fileName) {
  makeParents(file, path);
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0) H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  hsize_t dims[1] = {n};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t ds = H5Dcreate2(file, path.c_str(), fileType, space, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT);
  if (ds < 0) {
    H5Sclose(space);
    throw IoError(fileName + ": cannot create dataset " + path);
  }
  if (n > 0) H5Dwrite(ds, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(ds);
  H5Sclose(space);
  H5Fflush(file, H5F_SCOPE_GLOBAL);
}

}  // namespace

SeriesWriter::SeriesWriter(std::string h5Path, std::string group,
                           std::vector<std::string> columns)
    : path_(std::move(h5Path)), columns_(std::move(columns)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw IoError(path_ + ": cannot create the file (is the directory writable?)");
  group_ = H5Gcreate2(file_, ("/" + group).c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& c : columns_) {
    hsize_t dims[1] = {0}, maxDims[1] = {H5S_UNLIMITED}, chunk[1] = {256};
    hid_t space = H5Screate_simple(1, dims, maxDims);
    hid_t props = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(props, 1, chunk);
    hid_t ds = H5Dcreate2(group_, c.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, props,
                          H5P_DEFAULT);
    H5Pclose(props);
    H5Sclose(space);
    if (ds < 0) throw IoError(path_ + ": cannot create dataset " + c);
    datasets_.push_back(ds);
  }
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

SeriesWriter::SeriesWriter(std::string h5Path, std::string group, std::vector<std::string> columns,
                           Resume resume)
    : path_(std::move(h5Path)), columns_(std::move(columns)) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  file_ = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file_ < 0) throw IoError(path_ + ": cannot reopen the file to continue it (missing, or not HDF5?)");
  group_ = H5Gopen2(file_, ("/" + group).c_str(), H5P_DEFAULT);
  if (group_ < 0) throw IoError(path_ + ": has no group /" + group + " to continue");
  for (const auto& c : columns_) {
    hid_t ds = H5Dopen2(group_, c.c_str(), H5P_DEFAULT);
    if (ds < 0) throw IoError(path_ + ": has no column /" + group + "/" + c + " to continue");
    datasets_.push_back(ds);
    hid_t space = H5Dget_space(ds);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    H5Sclose(space);
    if (n < 0 || static_cast<std::size_t>(n) < resume.keepRows)
      throw IoError(path_ + ": /" + group + "/" + c + " has " + std::to_string(n) +
                    " rows, fewer than the " + std::to_string(resume.keepRows) + " to keep");
    hsize_t keep[1] = {resume.keepRows};
    if (H5Dset_extent(ds, keep) < 0) throw IoError(path_ + ": cannot cut /" + group + "/" + c);
  }
  rows_ = resume.keepRows;
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

SeriesWriter::~SeriesWriter() {
  try {
    flush();
  } catch (const std::exception&) {
    // A destructor cannot report it; flush() had its chance to throw while the run went on.
  }
  for (auto d : datasets_) H5Dclose(d);
  if (group_ >= 0) H5Gclose(group_);
  if (file_ >= 0) H5Fclose(file_);
}

void SeriesWriter::append(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    throw std::logic_error("SeriesWriter::append: row size does not match the columns");
  if (pending_.size() != columns_.size()) pending_.resize(columns_.size());
  if (pendingRows_ == 0) firstPending_ = std::chrono::steady_clock::now();
  for (std::size_t c = 0; c < columns_.size(); ++c) pending_[c].push_back(row[c]);
  ++pendingRows_;
  if (pendingRows_ >= kFlushRows ||
      std::chrono::duration<double>(std::chrono::steady_clock::now() - firstPending_).count() >=
          kFlushSeconds)
    flush();
}

void SeriesWriter::flush() {
  if (pendingRows_ == 0) return;
  // Room for these rows (twice their bytes: chunks and metadata), or a clear error now, with
  // the rows written before complete.
  requireFreeSpace(path_, 2 * 8 * pendingRows_ * columns_.size() + 4096,
                   std::to_string(pendingRows_) + " rows of its time series");
  hsize_t newSize[1] = {rows_ + pendingRows_}, start[1] = {rows_}, count[1] = {pendingRows_};
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    hid_t ds = datasets_[c];
    H5Dset_extent(ds, newSize);
    hid_t fileSpace = H5Dget_space(ds);
    H5Sselect_hyperslab(fileSpace, H5S_SELECT_SET, start, nullptr, count, nullptr);
    hid_t memSpace = H5Screate_simple(1, count, nullptr);
    herr_t rc = H5Dwrite(ds, H5T_NATIVE_DOUBLE, memSpace, fileSpace, H5P_DEFAULT, pending_[c].data());
    H5Sclose(memSpace);
    H5Sclose(fileSpace);
    if (rc < 0) throw IoError(path_ + ": cannot append to " + columns_[c] + " (disk full?)");
  }
  rows_ += pendingRows_;
  pendingRows_ = 0;
  for (auto& p : pending_) p.clear();
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

void SeriesWriter::setAttribute(const std::string& name, double value) {
  flush();  // the file then holds every row so far, as a reader of the attributes expects
  if (H5Aexists(group_, name.c_str()) > 0) H5Adelete(group_, name.c_str());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(group_, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Sclose(space);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

namespace {

// A scalar string attribute on `obj`, replacing one of that name.
void replaceStringAttribute(hid_t obj, const std::string& name, const std::string& value) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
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

void SeriesWriter::setAttribute(const std::string& name, const std::string& value) {
  flush();
  replaceStringAttribute(group_, name, value);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

void SeriesWriter::setColumnAttribute(const std::string& column, const std::string& name,
                                      const std::string& value) {
  std::size_t c = 0;
  while (c < columns_.size() && columns_[c] != column) ++c;
  if (c == columns_.size())
    throw std::logic_error("SeriesWriter::setColumnAttribute: no column " + column);
  replaceStringAttribute(datasets_[c], name, value);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

void SeriesWriter::writeArray(const std::string& path, const std::vector<double>& v) {
  write1d(file_, path, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), v.size(), path_);
}
void SeriesWriter::writeArray(const std::string& path, const std::vector<long long>& v) {
  write1d(file_, path, H5T_NATIVE_LLONG, H5T_STD_I64LE, v.data(), v.size(), path_);
}

}  // namespace sphdem::output
