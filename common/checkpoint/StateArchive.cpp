#include "common/checkpoint/StateArchive.hpp"

#include <hdf5.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

#include "common/Error.hpp"
#include "common/checkpoint/Checksum.hpp"
#include "common/output/DiskSpace.hpp"

namespace sphdem::checkpoint {
namespace {

template <class T> hid_t nativeType();
template <> hid_t nativeType<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t nativeType<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t nativeType<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t nativeType<std::uint8_t>() { return H5T_NATIVE_UINT8; }

template <class T> hid_t fileType();
template <> hid_t fileType<double>() { return H5T_IEEE_F64LE; }
template <> hid_t fileType<std::int64_t>() { return H5T_STD_I64LE; }
template <> hid_t fileType<std::int32_t>() { return H5T_STD_I32LE; }
template <> hid_t fileType<std::uint8_t>() { return H5T_STD_U8LE; }

const char* typeName(const StateArchive::Entry& e) {
  switch (e.index()) {
    case 0: return "float64";
    case 1: return "int64";
    case 2: return "int32";
    default: return "uint8";
  }
}

// Each dataset carries the FNV-1a 64 of its values' bytes (little-endian, as stored) in the
// attribute `fnv1a64`, checked when it is read.
constexpr const char* kChecksumAttribute = "fnv1a64";

bool writeChecksum(hid_t ds, std::uint64_t h) {
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(ds, kChecksumAttribute, H5T_STD_U64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = attr >= 0 && H5Awrite(attr, H5T_NATIVE_UINT64, &h) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  return ok;
}

std::optional<std::uint64_t> readChecksum(hid_t ds) {
  if (H5Aexists(ds, kChecksumAttribute) <= 0) return std::nullopt;
  hid_t attr = H5Aopen(ds, kChecksumAttribute, H5P_DEFAULT);
  std::uint64_t h = 0;
  const bool ok = attr >= 0 && H5Aread(attr, H5T_NATIVE_UINT64, &h) >= 0;
  if (attr >= 0) H5Aclose(attr);
  if (!ok) return std::nullopt;
  return h;
}

template <class T>
bool writeOne(hid_t file, const std::string& name, const std::vector<T>& v) {
  hsize_t dims[1] = {v.size()};
  hid_t space = H5Screate_simple(1, dims, nullptr);
  hid_t ds = H5Dcreate2(file, name.c_str(), fileType<T>(), space, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT);
  bool ok = ds >= 0;
  if (ok && !v.empty())
    ok = H5Dwrite(ds, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0;
  if (ok) ok = writeChecksum(ds, fnv1a64(v.data(), v.size() * sizeof(T)));
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
  return ok;
}

template <class T>
bool readOne(hid_t ds, std::size_t n, StateArchive::Entry& out) {
  std::vector<T> v(n);
  if (n > 0 && H5Dread(ds, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    return false;
  out = std::move(v);
  return true;
}

struct ReadContext {
  std::map<std::string, StateArchive::Entry>* entries;
  std::string failed;
  std::string checksumProblem;  // set when `failed` has a checksum missing or not matching
};

herr_t readVisitor(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* ctx = static_cast<ReadContext*>(data);
  hid_t ds = H5Dopen2(group, name, H5P_DEFAULT);
  if (ds < 0) {
    ctx->failed = name;
    return -1;
  }
  hid_t space = H5Dget_space(ds);
  hid_t type = H5Dget_type(ds);
  hssize_t n = H5Sget_simple_extent_npoints(space);
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  const H5T_sign_t sign = cls == H5T_INTEGER ? H5Tget_sign(type) : H5T_SGN_NONE;
  StateArchive::Entry entry;
  bool ok = n >= 0;
  const auto count = static_cast<std::size_t>(n < 0 ? 0 : n);
  if (ok && cls == H5T_FLOAT && size == 8) ok = readOne<double>(ds, count, entry);
  else if (ok && cls == H5T_INTEGER && size == 8) ok = readOne<std::int64_t>(ds, count, entry);
  else if (ok && cls == H5T_INTEGER && size == 4) ok = readOne<std::int32_t>(ds, count, entry);
  else if (ok && cls == H5T_INTEGER && size == 1 && sign == H5T_SGN_NONE)
    ok = readOne<std::uint8_t>(ds, count, entry);
  else ok = false;
  H5Tclose(type);
  H5Sclose(space);
  const auto stored = ok ? readChecksum(ds) : std::nullopt;
  H5Dclose(ds);
  if (!ok) {
    ctx->failed = name;
    return -1;
  }
  const std::uint64_t computed = std::visit(
      [](const auto& v) { return fnv1a64(v.data(), v.size() * sizeof(v[0])); }, entry);
  if (!stored || *stored != computed) {
    ctx->failed = name;
    ctx->checksumProblem =
        !stored ? "has no checksum (attribute fnv1a64): written by an older version, or edited"
                : "does not match its checksum (stored " + hex(*stored) + ", computed " +
                      hex(computed) + "): the file was changed or damaged after it was written";
    return -1;
  }
  (*ctx->entries)[name] = std::move(entry);
  return 0;
}

}  // namespace

const StateArchive::Entry& StateArchive::find(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end())
    throw IoError(source_ + ": checkpoint entry '" + name +
                  "' is missing (a checkpoint of another program or version?)");
  return it->second;
}

void StateArchive::throwTypeError(const std::string& name) const {
  throw IoError(source_ + ": checkpoint entry '" + name + "' has type " +
                 typeName(find(name)) + ", not the one this program writes");
}

void StateArchive::throwSizeError(const std::string& name, std::size_t got,
                                  std::size_t want) const {
  throw IoError(source_ + ": checkpoint entry '" + name + "' has " + std::to_string(got) +
                 " values, expected " + std::to_string(want) +
                 " (was the checkpoint made with another case?)");
}

double StateArchive::getDouble(const std::string& name) const {
  std::vector<double> v;
  get(name, v, 1);
  return v[0];
}

long long StateArchive::getInteger(const std::string& name) const {
  std::vector<std::int64_t> v;
  get(name, v, 1);
  return v[0];
}

bool StateArchive::getBool(const std::string& name) const {
  std::vector<std::uint8_t> v;
  get(name, v, 1);
  return v[0] != 0;
}

void StateArchive::write(const std::string& path) const {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string tmp = path + ".tmp";
  std::uintmax_t bytes = 0;
  for (const auto& [name, entry] : entries_)
    bytes += std::visit([](const auto& v) { return v.size() * sizeof(v[0]) + 1024; }, entry);
  output::requireFreeSpace(path, bytes + bytes / 4, "the checkpoint");
  hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0)
    throw IoError(tmp + ": cannot create the checkpoint file (" + std::strerror(errno) + ")");
  for (const auto& [name, entry] : entries_) {
    // (a plain reference: clang 14, which scripts/fuzz.sh uses, cannot capture a structured
    // binding)
    const std::string& key = name;
    const bool ok = std::visit([&](const auto& v) { return writeOne(file, key, v); }, entry);
    if (!ok) {
      H5Fclose(file);
      std::remove(tmp.c_str());
      throw IoError(tmp + ": cannot write checkpoint entry '" + name + "' (" +
                    std::strerror(errno) + ")");
    }
  }
  if (H5Fclose(file) < 0) {
    std::remove(tmp.c_str());
    throw IoError(tmp + ": cannot close the checkpoint file (" + std::strerror(errno) + ")");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(path + ": cannot move the checkpoint into place: " + ec.message());
}

StateArchive StateArchive::read(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  StateArchive a;
  a.source_ = path;
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw IoError(path + ": cannot open the checkpoint (missing or not HDF5)");
  ReadContext ctx{&a.entries_, {}, {}};
  herr_t rc = H5Literate(file, H5_INDEX_NAME, H5_ITER_INC, nullptr, readVisitor, &ctx);
  H5Fclose(file);
  if (rc < 0 && !ctx.checksumProblem.empty())
    throw IoError(path + ": checkpoint dataset '" + ctx.failed + "' " + ctx.checksumProblem +
                  "; restart from another checkpoint or start afresh");
  if (rc < 0)
    throw IoError(path + ": checkpoint entry '" + ctx.failed +
                  "' cannot be read (not a 1-D float64/int64/int32/uint8 dataset)");
  return a;
}

}  // namespace sphdem::checkpoint
