// A toy participant built against the installed package only: either side of a coupled run
// with three interface particles. The solid sends its particles each window and checks that the
// forces it gets back are the ones the toy fluid computed from them; the fluid answers with a
// force that depends on the state it received (f = -k x, reaction = -sum f), so a relay that
// loses or mixes data is caught. Exits 0 after the last window, 1 on a mismatch.
//   toy_participant solid|fluid ENDPOINT CASE_FILE
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "Participant.hpp"

namespace {

constexpr double kStiffness = 2.0;  // N/m, the toy fluid's force law

// The case hash the coupler compares (proto/README.md): FNV-1a 64 of the case file's bytes,
// 16 lower-case hex digits.
std::string caseHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  unsigned long long h = 14695981039346656037ULL;
  for (unsigned char c : text.str()) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: toy_participant solid|fluid ENDPOINT CASE_FILE\n");
    return 2;
  }
  const std::string side = argv[1];
  using sphdem::coupling::Role;
  sphdem::coupling::ParticipantOptions o;
  o.name = "toy_" + side;
  o.role = side == "solid" ? Role::Solid : Role::Fluid;
  o.endpoint = argv[2];
  o.caseHash = caseHash(argv[3]);
  o.timeoutSeconds = 20;
  o.connectTimeoutSeconds = 30;
  o.program = "toy_participant";
  sphdem::coupling::Participant p(o);
  p.initialize();
  std::uint64_t windows = 0;
  while (p.isCouplingOngoing()) {
    if (side == "solid") {
      sphdem::coupling::InterfaceState s;
      s.resize(3);
      for (std::size_t i = 0; i < 3; ++i) {
        s.ids[i] = static_cast<std::int64_t>(10 + i);
        s.x[i] = 0.01 * static_cast<double>(i + 1) + 1e-3 * static_cast<double>(p.window());
        s.y[i] = 0.02;
        s.radius[i] = 5e-4;
      }
      s.window = p.window();
      s.time = p.time();
      p.writeState(s);
      const auto f = p.readForces();
      for (std::size_t i = 0; i < 3; ++i)
        if (f.ids[i] != s.ids[i] || std::abs(f.fx[i] + kStiffness * s.x[i]) > 1e-15) {
          std::fprintf(stderr, "toy solid: window %llu, particle %zu: force %g, expected %g\n",
                       static_cast<unsigned long long>(p.window()), i, f.fx[i],
                       -kStiffness * s.x[i]);
          return 1;
        }
      p.advance(p.maxTimeStepSize());
    } else {
      const auto s = p.readState();
      sphdem::coupling::InterfaceForces f;
      f.window = s.window;
      f.time = s.time;
      f.ids = s.ids;
      f.fx.resize(s.size());
      f.fy.assign(s.size(), 0.0);
      for (std::size_t i = 0; i < s.size(); ++i) {
        f.fx[i] = -kStiffness * s.x[i];
        f.reactionX -= f.fx[i];
      }
      p.advance(p.maxTimeStepSize());
      p.writeForces(f);
    }
    ++windows;
  }
  p.finalize();
  std::printf("toy_%s: %llu windows\n", side.c_str(), static_cast<unsigned long long>(windows));
  return 0;
}
