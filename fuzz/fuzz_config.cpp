// libFuzzer target: a case file's text through every program's schema — the coupler's
// ([case], [coupling], [output]), solid_dem's (loadSolidCase: [case], [output], [solid] and its
// cross-key validate()) and fluid_sph's (loadFluidCase, which reads a path: the text goes
// through a scratch file). A refusal is a UserError (ConfigError, IoError) whose message names
// the file; anything else (a crash, a sanitizer report, another exception type, a refusal
// that does not name the file) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "common/Error.hpp"
#include "common/config/CaseFile.hpp"
#include "common/config/CaseSettings.hpp"
#include "common/config/CouplingSettings.hpp"
#include "fluid_sph/FluidRun.hpp"
#include "solid_dem/config/SolidConfig.hpp"

using namespace sphdem;

namespace {

const std::string kName = "fuzz.toml";

std::string scratchPath() {
  const char* dir = std::getenv("TMPDIR");
  static const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/sphdem_fuzz_" +
                                  std::to_string(::getpid()) + ".toml";
  return path;
}

void expectNamed(const UserError& e, const std::string& file) {
  if (std::string(e.what()).find(file) == std::string::npos) {
    std::fprintf(stderr, "a refusal does not name the file %s: %s\n", file.c_str(), e.what());
    std::abort();
  }
}

void couplerView(const config::CaseFile& file) {
  config::CaseSettings c;
  config::CouplingSettings k;
  config::OutputSettings o;
  config::Schema cs, ks, os;
  config::declare(cs, c);
  config::declare(ks, k);
  config::declare(os, o);
  file.parse("case", cs);
  file.parse("coupling", ks);
  file.parse("output", os, false);
  (void)config::resolveEndpoint(k, "/tmp/run");
  (void)config::hashText(file.text());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto file = config::CaseFile::fromString(text, kName);
    try {
      couplerView(file);
    } catch (const UserError& e) {
      expectNamed(e, kName);
    }
    try {
      (void)solid::loadSolidCase(file);
    } catch (const UserError& e) {
      expectNamed(e, kName);
    }
  } catch (const UserError& e) {
    expectNamed(e, kName);
    return 0;  // the TOML itself was refused; fluid_sph would refuse it the same way
  }
  const std::string path = scratchPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  try {
    (void)fluid::loadFluidCase(path);
  } catch (const UserError& e) {
    expectNamed(e, path);
  }
  return 0;
}
