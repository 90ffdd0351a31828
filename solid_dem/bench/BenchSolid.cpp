// bench_solid: times a fixed number of steps of a large bonded plate (hexagonal packing, left
// edge clamped, under gravity) on each requested thread count, and prints particle-steps/s and
// bond-updates/s. Also prints a checksum of the final displacements per thread count.
//   bench_solid [--width 0.5] [--height 0.22] [--radius 5e-4] [--steps 200] [--threads 1,2]
#include <CLI/CLI.hpp>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;

int main(int argc, char** argv) {
  CLI::App app{"bench_solid: bonded-plate throughput of solid_dem"};
  double width = 0.5, height = 0.22, radius = 5e-4;
  int steps = 200, warmup = 20;
  std::vector<int> threads{1, 2};
  app.add_option("--width", width, "Plate width [m]");
  app.add_option("--height", height, "Plate height [m]");
  app.add_option("--radius", radius, "Particle radius [m]");
  app.add_option("--steps", steps, "Timed steps");
  app.add_option("--warmup", warmup, "Untimed steps first");
  app.add_option("--threads", threads, "Thread counts")->delimiter(',');
  CLI11_PARSE(app, argc, argv);

  SolidConfig c;
  c.density = 2800;
  c.youngsModulus = 70e9;
  c.poissonRatio = 0.33;
  c.tensileStrength = 310e6;
  c.damping.model = "local";
  BodyConfig body;
  body.name = "plate";
  body.size = {width, height};
  body.radius = radius;
  c.bodies.push_back(body);
  BoundaryConfig clamp;
  clamp.name = "left";
  clamp.kind = "clamp";
  clamp.min = {-1, -1};
  clamp.max = {2.5 * radius, height + 1};
  c.boundaries.push_back(clamp);

  std::printf("%8s %10s %10s %8s %12s %16s %16s %14s\n", "threads", "particles", "bonds", "steps",
              "wall_s", "particle-steps/s", "bond-updates/s", "checksum");
  for (int t : threads) {
    omp_set_num_threads(t);
    Solver s(c, {0.0, -9.81}, "bench");
    const double dt = s.stableTimeStep();
    for (int k = 0; k < warmup; ++k) s.step(dt);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) s.step(dt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double sum = 0;
    for (std::size_t i = 0; i < s.particles().size(); ++i) sum += s.particles().uy[i];
    const double n = static_cast<double>(s.particles().size());
    const double m = static_cast<double>(s.bonds().size());
    std::printf("%8d %10zu %10zu %8d %12.4f %16.4g %16.4g %14.8e\n", t, s.particles().size(),
                s.bonds().size(), steps, wall, n * steps / wall, m * steps / wall, sum);
  }
  return 0;
}
