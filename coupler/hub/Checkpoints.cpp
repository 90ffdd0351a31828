#include "Checkpoints.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "common/Error.hpp"

namespace sphdem::coupling {
namespace fs = std::filesystem;

namespace {

void writeAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::trunc);
    o << text;
    o.flush();
    if (!o) throw IoError(tmp + ": cannot be written (is the run directory writable?)");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw IoError(path + ": cannot be replaced: " + ec.message());
}

}  // namespace

std::string checkpointWindowDir(const std::string& dir, std::uint64_t window) {
  char name[32];
  std::snprintf(name, sizeof name, "/w%06llu", static_cast<unsigned long long>(window));
  return dir + name;
}

void writeCouplerCheckpoint(const std::string& dir, const CouplerCheckpoint& c) {
  const std::string wdir = checkpointWindowDir(dir, c.window);
  std::error_code ec;
  fs::create_directories(wdir, ec);
  if (ec) throw IoError(wdir + ": cannot be created: " + ec.message());
  std::ostringstream t;
  t.precision(17);
  t << "# The coupler's state at the start of this window (see coupler/hub/Checkpoints.hpp).\n"
    << "window = " << c.window << "\n"
    << "time = " << c.time << "\n"
    << "largest_residual = " << c.largestResidual << "\n"
    << "case_hash = \"" << c.caseHash << "\"\n";
  writeAtomically(wdir + "/coupler.toml", t.str());
  // Keep this and the previous complete checkpoint.
  std::string previous;
  if (std::ifstream in(dir + "/latest"); in) std::getline(in, previous);
  writeAtomically(dir + "/latest", fs::path(wdir).filename().string() + "\n");
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.size() != 7 || name[0] != 'w') continue;
    if (name == previous || name == fs::path(wdir).filename().string()) continue;
    if (name < fs::path(wdir).filename().string()) fs::remove_all(entry.path(), ec);
  }
}

std::optional<CouplerCheckpoint> readLatestCheckpoint(const std::string& dir,
                                                      const std::string& caseHash) {
  const std::string latest = dir + "/latest";
  std::ifstream in(latest);
  if (!in) return std::nullopt;
  std::string name;
  std::getline(in, name);
  const std::string wdir = dir + "/" + name;
  const std::string file = wdir + "/coupler.toml";
  if (name.size() != 7 || name[0] != 'w')
    throw IoError(latest + ": names '" + name + "', expected wNNNNNN");
  toml::table t;
  try {
    t = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw IoError(file + ": cannot read the coupler's checkpoint: " + std::string(e.description()));
  }
  CouplerCheckpoint c;
  auto window = t["window"].value<std::int64_t>();
  auto time = t["time"].value<double>();
  auto residual = t["largest_residual"].value<double>();
  auto hash = t["case_hash"].value<std::string>();
  if (!window || !time || !residual || !hash || *window <= 0)
    throw IoError(file + ": incomplete (window > 0, time, largest_residual, case_hash expected)");
  c.window = static_cast<std::uint64_t>(*window);
  c.time = *time;
  c.largestResidual = *residual;
  c.caseHash = *hash;
  if (c.caseHash != caseHash)
    throw IoError(file + ": made with case hash " + c.caseHash + ", but this case's is " + caseHash +
                  ": a restart needs the same case file");
  for (const char* side : {"fluid.h5", "solid.h5"})
    if (!fs::exists(wdir + "/" + side))
      throw IoError(wdir + "/" + side + ": missing, so the checkpoint is incomplete");
  return c;
}

}  // namespace sphdem::coupling
