#pragma once
// A solver's restart state: named arrays (double, int64, int32, uint8) and scalars, written
// to one HDF5 file (a dataset per entry) and read back exactly — bit for bit — so a restarted
// run continues as if never stopped. The file is written beside its final name and renamed
// into place, so a checkpoint is either complete or absent, never half-written.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace sphdem::checkpoint {

class StateArchive {
 public:
  using Entry = std::variant<std::vector<double>, std::vector<std::int64_t>,
                             std::vector<std::int32_t>, std::vector<std::uint8_t>>;

  template <class T>
  void put(const std::string& name, const std::vector<T>& values) {
    entries_[name] = values;
  }
  void put(const std::string& name, double value) { entries_[name] = std::vector<double>{value}; }
  void put(const std::string& name, long long value) {
    entries_[name] = std::vector<std::int64_t>{static_cast<std::int64_t>(value)};
  }
  void put(const std::string& name, bool value) {
    entries_[name] = std::vector<std::uint8_t>{static_cast<std::uint8_t>(value)};
  }

  /// Copies entry `name` into `out`. Throws IoError (naming the file, the entry and what was
  /// found) if it is missing or of another type.
  template <class T>
  void get(const std::string& name, std::vector<T>& out) const {
    const auto& e = find(name);
    if (const auto* v = std::get_if<std::vector<T>>(&e)) {
      out = *v;
      return;
    }
    throwTypeError(name);
  }
  /// As get(), and the length must be `expected`.
  template <class T>
  void get(const std::string& name, std::vector<T>& out, std::size_t expected) const {
    get(name, out);
    if (out.size() != expected) throwSizeError(name, out.size(), expected);
  }
  double getDouble(const std::string& name) const;
  long long getInteger(const std::string& name) const;
  bool getBool(const std::string& name) const;
  bool has(const std::string& name) const { return entries_.count(name) != 0; }

  /// Writes every entry to `path` (via `path`.tmp and a rename). Throws IoError.
  void write(const std::string& path) const;
  /// Reads a file written by write(). Throws IoError naming the file.
  static StateArchive read(const std::string& path);

  const std::string& source() const { return source_; }

 private:
  const Entry& find(const std::string& name) const;
  [[noreturn]] void throwTypeError(const std::string& name) const;
  [[noreturn]] void throwSizeError(const std::string& name, std::size_t got, std::size_t want) const;

  std::map<std::string, Entry> entries_;
  std::string source_ = "checkpoint";
};

}  // namespace sphdem::checkpoint
