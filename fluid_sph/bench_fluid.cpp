// bench_fluid: the dam-break geometry (Koshizuka & Oka) at a given total particle count, run for
// a fixed number of steps on 1 and 2 threads; prints particle-steps/s (fluid and wall particles
// counted) and neighbours per fluid particle.
//   bench_fluid [--sizes 20000,80000,320000] [--particle-steps 2e7] [--threads 1,2] [--json F]
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "fluid_sph/FluidSolver.hpp"

using namespace sphdem::fluid;

namespace {

FluidParams damBreak(double dp) {
  FluidParams p;
  p.spacing = dp;
  p.artificialViscosity = 0.02;
  p.blocks.push_back({{0.0, 0.0}, {0.146, 0.292}, false});
  p.segments.push_back({{-0.01, 0.0}, {0.594, 0.0}, false});
  p.segments.push_back({{0.584, 0.0}, {0.584, 0.584}, false});
  p.segments.push_back({{0.0, 0.584}, {0.0, 0.0}, false});
  return p;
}

// Total particles ≈ (0.146 · 0.292)/dp² fluid + 2 · 3.36 m / (dp/2) wall: solve for dp.
double spacingFor(double n) {
  const double a = 0.146 * 0.292, b = 4 * (0.604 + 2 * 0.584);
  return (b + std::sqrt(b * b + 4 * n * a)) / (2 * n);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_fluid: fluid_sph throughput on the dam break"};
  std::vector<double> sizes{20000, 80000, 320000};
  std::vector<int> threads{1, 2};
  double particleSteps = 2e7;
  std::string json;
  app.add_option("--sizes", sizes, "Total particle counts")->delimiter(',');
  app.add_option("--threads", threads, "Thread counts")->delimiter(',');
  app.add_option("--particle-steps", particleSteps, "Work per measurement (steps = this / N)");
  app.add_option("--json", json, "Also write the results as JSON here");
  CLI11_PARSE(app, argc, argv);

  std::printf("%10s %8s %8s %7s %8s %14s %12s %9s\n", "particles", "fluid", "dp[mm]", "threads",
              "steps", "part-steps/s", "neighbours", "speedup");
  std::string rows;
  for (double n : sizes) {
    const FluidParams p = damBreak(spacingFor(n));
    double base = 0;
    for (int t : threads) {
      omp_set_num_threads(t);
      FluidSolver s(p, {0.0, -9.81}, "bench");
      const double dt = s.stableTimeStep();
      for (int k = 0; k < 5; ++k) s.step(dt);  // warm-up: first touches, list stride
      const auto total = static_cast<double>(s.particles().size());
      const int steps = std::max(10, static_cast<int>(particleSteps / total));
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k) s.step(dt);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = total * steps / secs;
      if (t == threads.front()) base = rate;
      std::printf("%10.0f %8zu %8.3f %7d %8d %14.3e %12.1f %9.2f\n", total,
                  s.particles().count(Kind::Fluid), 1e3 * p.spacing, t, steps, rate,
                  s.meanNeighbours(), rate / base);
      std::fflush(stdout);
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "%s    {\"particles\": %.0f, \"fluid\": %zu, \"dp\": %.6g, \"threads\": %d, "
                    "\"steps\": %d, \"particle_steps_per_s\": %.6g, \"neighbours\": %.3f}",
                    rows.empty() ? "" : ",\n", total, s.particles().count(Kind::Fluid),
                    p.spacing, t, steps, rate, s.meanNeighbours());
      rows += buf;
    }
  }
  if (!json.empty()) std::ofstream(json) << "{\"results\": [\n" << rows << "\n]}\n";
  return 0;
}
