// bench_fluid: the dam-break geometry (Koshizuka & Oka) at a given total particle count, run for
// a fixed number of steps on 1 and 2 threads; prints particle-steps/s (fluid and wall particles
// counted), neighbours per fluid particle and bytes per particle (the capacities of the solver's
// particle arrays, scratch, cell grid and neighbour list, FluidSolver::memoryBytes(), divided by
// the particle count: not the resident set), and particle-steps per CPU second (all threads'
// CPU time). --checksum also prints a hash of the final state
// (positions, velocities, densities, pressures in id order): a change that keeps the physics
// bit for bit keeps it. With --repeats R each point is run R times on a fresh solver (the
// thread counts alternating, so each meets the machine's slow and fast phases alike) and the
// fastest run is reported: on a shared VM a single run of a point varied by 25 % and more.
//   bench_fluid [--sizes 20000,80000,320000,1300000] [--particle-steps 2e7] [--threads 1,2]
//               [--repeats 1] [--json F] [--checksum]
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <numeric>
#include <string>
#include <vector>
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

// CPU time of the whole process (all threads) [s]: on a loaded machine, steps per CPU second
// on one thread is the one-core rate the wall clock cannot show.
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// FNV-1a over the bits of every particle's state, in id order.
std::uint64_t stateHash(const ParticleSet& ps) {
  std::vector<std::size_t> byId(ps.size());
  std::iota(byId.begin(), byId.end(), std::size_t{0});
  std::sort(byId.begin(), byId.end(), [&](auto a, auto b) { return ps.id[a] < ps.id[b]; });
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i : byId)
    for (const auto* a : {&ps.x, &ps.y, &ps.vx, &ps.vy, &ps.rho, &ps.p}) {
      std::uint64_t bits;
      std::memcpy(&bits, &(*a)[i], sizeof bits);
      for (int b = 0; b < 8; ++b) h = (h ^ ((bits >> (8 * b)) & 0xff)) * 1099511628211ull;
    }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_fluid: fluid_sph throughput on the dam break"};
  std::vector<double> sizes{20000, 80000, 320000, 1300000};
  std::vector<int> threads{1, 2};
  double particleSteps = 2e7;
  std::string json;
  bool checksum = false;
  app.add_option("--sizes", sizes, "Total particle counts")->delimiter(',');
  app.add_option("--threads", threads, "Thread counts")->delimiter(',');
  app.add_option("--particle-steps", particleSteps, "Work per measurement (steps = this / N)");
  app.add_option("--json", json, "Also write the results as JSON here");
  app.add_flag("--checksum", checksum, "Also print a hash of the final state");
  int repeats = 1;
  app.add_option("--repeats", repeats, "Runs per point, the fastest reported")
      ->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);

  std::printf("%10s %8s %8s %7s %8s %14s %12s %9s %10s %14s%s\n", "particles", "fluid",
              "dp[mm]", "threads", "steps", "part-steps/s", "neighbours", "speedup",
              "bytes/part", "per CPU s", checksum ? "  state hash" : "");
  std::string rows;
  struct Run {
    double total = 0, rate = 0, cpuRate = 0, bytes = 0, neighbours = 0;
    std::size_t fluid = 0;
    int steps = 0;
    std::uint64_t hash = 0;
  };
  for (double n : sizes) {
    const FluidParams p = damBreak(spacingFor(n));
    std::vector<Run> best(threads.size());
    std::vector<std::vector<double>> rates(threads.size());
    for (int rep = 0; rep < repeats; ++rep)
      for (std::size_t ti = 0; ti < threads.size(); ++ti) {
        omp_set_num_threads(threads[ti]);
        FluidSolver s(p, {0.0, -9.81}, "bench");
        const double dt = s.stableTimeStep();
        for (int k = 0; k < 5; ++k) s.step(dt);  // warm-up: first touches, list stride
        Run r;
        r.total = static_cast<double>(s.particles().size());
        r.steps = std::max(10, static_cast<int>(particleSteps / r.total));
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpuSeconds();
        for (int k = 0; k < r.steps; ++k) s.step(dt);
        const double secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        r.rate = r.total * r.steps / secs;
        r.cpuRate = r.total * r.steps / (cpuSeconds() - c0);
        r.bytes = static_cast<double>(s.memoryBytes()) / r.total;
        r.neighbours = s.meanNeighbours();
        r.fluid = s.particles().count(Kind::Fluid);
        if (checksum) r.hash = stateHash(s.particles());
        rates[ti].push_back(r.rate);
        if (r.rate > best[ti].rate) best[ti] = r;
      }
    for (std::size_t ti = 0; ti < threads.size(); ++ti) {
      const Run& r = best[ti];
      const int t = threads[ti];
      std::printf("%10.0f %8zu %8.3f %7d %8d %14.3e %12.1f %9.2f %10.0f %14.3e", r.total,
                  r.fluid, 1e3 * p.spacing, t, r.steps, r.rate, r.neighbours,
                  r.rate / best.front().rate, r.bytes, r.cpuRate);
      if (checksum) std::printf("  %016llx", static_cast<unsigned long long>(r.hash));
      std::printf("\n");
      std::fflush(stdout);
      std::string list;
      for (double v : rates[ti]) list += (list.empty() ? "" : ", ") + std::to_string(v);
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "%s    {\"particles\": %.0f, \"fluid\": %zu, \"dp\": %.6g, \"threads\": %d, "
                    "\"steps\": %d, \"particle_steps_per_s\": %.6g, \"neighbours\": %.3f, "
                    "\"bytes_per_particle\": %.1f, \"particle_steps_per_cpu_s\": %.6g, "
                    "\"runs_particle_steps_per_s\": [",
                    rows.empty() ? "" : ",\n", r.total, r.fluid, p.spacing, t, r.steps, r.rate,
                    r.neighbours, r.bytes, r.cpuRate);
      rows += buf + list + "]}";
    }
  }
  if (!json.empty()) std::ofstream(json) << "{\"results\": [\n" << rows << "\n]}\n";
  return 0;
}
