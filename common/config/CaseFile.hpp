#pragma once
// One case file (TOML) holding every process's sections: [case] [coupling] [fluid] [solid]
// [output] [gauges]. Each program parses only the sections it owns, through their Schemas; a
// top-level name outside that set is an error.
#include <string>
#include <vector>

#include "common/config/Schema.hpp"

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace sphdem::config {

class CaseFile {
 public:
  /// Reads and parses `path`. Throws ConfigError (missing file, TOML syntax error with line and
  /// column, unknown top-level section).
  explicit CaseFile(std::string path);
  /// Parses a TOML text held in memory (tests, built-in default cases). `name` is used in
  /// messages in place of a path.
  static CaseFile fromString(const std::string& text, std::string name);
  ~CaseFile();
  CaseFile(CaseFile&&) noexcept;
  CaseFile& operator=(CaseFile&&) noexcept;

  const std::string& path() const { return path_; }
  bool has(const std::string& section) const;
  /// Parses [section] with `schema`. A missing section is parsed as empty (so required keys
  /// report themselves) unless `mustExist`, which reports the section.
  void parse(const std::string& section, const Schema& schema, bool mustExist = true) const;
  /// The file's text, for a case hash and for copying the case into the run directory.
  const std::string& text() const { return text_; }

  static const std::vector<std::string>& sections();

 private:
  CaseFile() = default;
  void load(const std::string& text);
  std::string path_;
  std::string text_;
  toml::table* root_ = nullptr;
};

/// FNV-1a hash of a text, as 16 hex digits (the case hash of the coupling handshake).
std::string hashText(const std::string& text);

}  // namespace sphdem::config
