#pragma once
// The project's one version number (CMakeLists.txt project(VERSION)) and the git commit the
// binary was built from, for every program's --version and for the run logs.
#include <string>

namespace sphdem {

const char* projectVersion();  // "0.1.0"
const char* gitCommit();       // "4c8d550a1b2c", "...-dirty", or "" outside a git checkout

/// "fluid_sph 0.1.0 (git 4c8d550a1b2c)", or without the parenthesis when the commit is unknown.
inline std::string versionLine(const std::string& program) {
  std::string line = program + " " + projectVersion();
  if (*gitCommit()) line += std::string(" (git ") + gitCommit() + ")";
  return line;
}

}  // namespace sphdem
