#include "Checkpoints.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "common/Error.hpp"
#include "common/checkpoint/Checksum.hpp"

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
    << "case_hash = \"" << c.caseHash << "\"\n"
    << "# The manifest: each side's file as it confirmed it (FNV-1a 64 of its bytes).\n";
  for (const char* side : {"fluid", "solid"}) {
    const std::string file = wdir + "/" + side + ".h5";
    const auto h = checkpoint::fileChecksum(file);
    if (!h) throw IoError(file + ": cannot be read back to record its checksum");
    t << side << "_fnv1a64 = \"" << checkpoint::hex(*h) << "\"\n";
  }
  const std::string body = t.str();  // the manifest's checksum covers every line above it
  t << "manifest_fnv1a64 = \"" << checkpoint::hex(checkpoint::fnv1a64(body.data(), body.size()))
    << "\"\n";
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
  // The manifest's own checksum covers every line before it (an edited time or window).
  std::string text;
  {
    std::ifstream m(file, std::ios::binary);
    if (!m) throw IoError(file + ": missing, so the checkpoint is incomplete");
    text.assign(std::istreambuf_iterator<char>(m), std::istreambuf_iterator<char>());
  }
  const std::string key = "manifest_fnv1a64 = \"";
  const auto at = text.rfind(key);
  if (at == std::string::npos)
    throw IoError(file + ": has no manifest_fnv1a64 line: written by an older version, or edited");
  const std::string stored = text.substr(at + key.size(), 16);
  const std::string computed = checkpoint::hex(checkpoint::fnv1a64(text.data(), at));
  if (stored != computed)
    throw IoError(file + ": does not match its manifest checksum (stored " + stored +
                  ", computed " + computed + "): it was changed after it was written");
  toml::table t;
  try {
    t = toml::parse(text, file);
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
  if (!std::isfinite(c.time) || !std::isfinite(c.largestResidual) || c.largestResidual < 0)
    throw IoError(file + ": time = " + std::to_string(c.time) + ", largest_residual = " +
                  std::to_string(c.largestResidual) + ": both must be finite, the residual >= 0");
  for (const char* side : {"fluid", "solid"}) {
    const std::string path = wdir + "/" + side + ".h5";
    if (!fs::exists(path)) throw IoError(path + ": missing, so the checkpoint is incomplete");
    const auto want = t[std::string(side) + "_fnv1a64"].value<std::string>();
    if (!want) throw IoError(file + ": has no " + side + "_fnv1a64 (the manifest is incomplete)");
    const auto h = checkpoint::fileChecksum(path);
    if (!h || checkpoint::hex(*h) != *want)
      throw IoError(path + ": is not the file the " + side + " confirmed for window " +
                    std::to_string(c.window) + " (checksum " + (h ? checkpoint::hex(*h) : "unreadable") +
                    ", the manifest " + file + " says " + *want +
                    "): it was changed, damaged or copied from another checkpoint");
  }
  return c;
}

}  // namespace sphdem::coupling
