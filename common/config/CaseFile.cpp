#include "common/config/CaseFile.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/Error.hpp"
#include "common/checkpoint/Checksum.hpp"

namespace sphdem::config {

const std::vector<std::string>& CaseFile::sections() {
  static const std::vector<std::string> names{"case", "coupling", "fluid", "solid", "output",
                                               "gauges"};
  return names;
}

CaseFile::CaseFile(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  const auto status = std::filesystem::status(path_, ec);
  if (!std::filesystem::exists(status))
    throw ConfigError(path_ + ": cannot open the case file: it does not exist (give the path "
                      "of a TOML case file, e.g. configs/elastic_gate.toml)");
  if (std::filesystem::is_directory(status))
    throw ConfigError(path_ + ": cannot open the case file: it is a directory, not a TOML file");
  std::ifstream in(path_, std::ios::binary);
  if (!in)
    throw ConfigError(path_ + ": cannot open the case file: " + std::strerror(errno) +
                      " (is it readable?)");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad())
    throw ConfigError(path_ + ": cannot read the case file: " + std::strerror(errno));
  load(s.str());
}

CaseFile CaseFile::fromString(const std::string& text, std::string name) {
  CaseFile c;
  c.path_ = std::move(name);
  c.load(text);
  return c;
}

CaseFile::~CaseFile() { delete root_; }
CaseFile::CaseFile(CaseFile&& o) noexcept
    : path_(std::move(o.path_)), text_(std::move(o.text_)), root_(o.root_) {
  o.root_ = nullptr;
}
CaseFile& CaseFile::operator=(CaseFile&& o) noexcept {
  std::swap(path_, o.path_);
  std::swap(text_, o.text_);
  std::swap(root_, o.root_);
  return *this;
}

void CaseFile::load(const std::string& text) {
  text_ = text;
  try {
    root_ = new toml::table(toml::parse(text_, path_));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError(path_ + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& [k, node] : *root_) {
    std::string key{k.str()};
    const auto& names = sections();
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      auto guess = closestMatch(key, names);
      throw ConfigError(path_ + ": unknown top-level section [" + key + "]." +
                        (guess ? " Did you mean [" + *guess + "]?" : "") +
                        " Valid sections: [case], [coupling], [fluid], [solid], [output], [gauges].");
    }
    if (!node.is_table())
      throw ConfigError(path_ + ": '" + key + "' must be a section ([" + key + "]), not a value");
  }
}

bool CaseFile::has(const std::string& section) const { return root_->contains(section); }

void CaseFile::parse(const std::string& section, const Schema& schema, bool mustExist) const {
  const toml::table* t = (*root_)[section].as_table();
  if (!t) {
    if (mustExist)
      throw ConfigError(path_ + ": missing section [" + section + "]. " +
                        "Run with --config-reference for its keys.");
    toml::table empty;
    schema.parse(empty, Location{path_, section});
    return;
  }
  schema.parse(*t, Location{path_, section});
}

std::string hashText(const std::string& text) {
  return checkpoint::hex(checkpoint::fnv1a64(text.data(), text.size()));
}

}  // namespace sphdem::config
