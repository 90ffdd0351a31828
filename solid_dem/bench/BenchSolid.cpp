// bench_solid: times a fixed amount of work on a bonded plate (hexagonal packing, left edge
// clamped, under gravity) on each requested thread count, and prints particle-steps/s,
// bond-updates/s, neighbours per particle (bonds + contact candidates), bytes per particle and a
// checksum of the final displacements.
//   bench_solid [--sizes 10000,100000,1000000] [--particle-steps 2e7] [--threads 1,2] [--json F]
//   bench_solid [--width 0.5] [--height 0.22] [--radius 5e-4] [--steps 200]   (one plate)
// With --sizes, the plate keeps the --width:--height aspect and the --radius and is scaled to
// about that many discs. Steps per point: --steps if > 0, else --particle-steps / particles
// (at least --min-steps). Each point is run --repeats times and the fastest is kept.
#include <CLI/CLI.hpp>
#include <malloc.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "solid_dem/solver/Solver.hpp"

using namespace sphdem::solid;

namespace {

// Resident set size of this process [bytes] (0 if /proc is unreadable).
double residentBytes() {
  std::ifstream in("/proc/self/statm");
  long long pages = 0, resident = 0;
  if (!(in >> pages >> resident)) return 0;
  return static_cast<double>(resident) * 4096.0;
}

SolidConfig plate(double width, double height, double radius) {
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
  return c;
}

struct Point {
  std::size_t particles = 0, bonds = 0, contacts = 0;
  int threads = 0, steps = 0;
  double wall = 0, bytesPerParticle = 0, checksum = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_solid: bonded-plate throughput of solid_dem"};
  double width = 0.5, height = 0.22, radius = 5e-4, particleSteps = 2e7;
  int steps = 0, warmup = 20, minSteps = 10, repeats = 1;
  std::vector<double> sizes;
  std::vector<int> threads{1, 2};
  std::string json;
  app.add_option("--sizes", sizes, "Approximate disc counts (scales the plate)")->delimiter(',');
  app.add_option("--width", width, "Plate width [m] (the aspect with --sizes)");
  app.add_option("--height", height, "Plate height [m] (the aspect with --sizes)");
  app.add_option("--radius", radius, "Particle radius [m]");
  app.add_option("--steps", steps, "Timed steps per point (0: from --particle-steps)");
  app.add_option("--particle-steps", particleSteps, "Work per point when --steps is 0");
  app.add_option("--min-steps", minSteps, "At least this many timed steps");
  app.add_option("--warmup", warmup, "Untimed steps first");
  app.add_option("--repeats", repeats, "Runs per point; the fastest is reported");
  app.add_option("--threads", threads, "Thread counts")->delimiter(',');
  app.add_option("--json", json, "Also write the results as JSON here");
  CLI11_PARSE(app, argc, argv);

  // Plates to run: one per size (hexagonal cell area 2√3 r²), or the one given.
  std::vector<std::pair<double, double>> plates;
  if (sizes.empty()) {
    plates.emplace_back(width, height);
  } else {
    for (double n : sizes) {
      const double area = n * 2.0 * std::sqrt(3.0) * radius * radius;
      const double s = std::sqrt(area / (width * height));
      plates.emplace_back(width * s, height * s);
    }
  }

  std::printf("%10s %10s %8s %7s %8s %10s %16s %16s %11s %10s %16s\n", "particles", "bonds",
              "contacts", "threads", "steps", "wall_s", "particle-steps/s", "bond-updates/s",
              "neighbours", "bytes/part", "checksum");
  std::vector<Point> points;
  for (auto [w, h] : plates) {
    const SolidConfig c = plate(w, h, radius);
    for (int t : threads) {
      omp_set_num_threads(t);
      Point best;
      for (int rep = 0; rep < std::max(1, repeats); ++rep) {
        ::malloc_trim(0);  // so the resident-size difference is this solver's
        const double rss0 = residentBytes();
        Solver s(c, {0.0, -9.81}, "bench");
        const double dt = s.stableTimeStep();
        for (int k = 0; k < warmup; ++k) s.step(dt);
        const double rss1 = residentBytes();
        Point p;
        p.particles = s.particles().size();
        p.threads = t;
        p.steps = steps > 0 ? steps
                            : std::max(minSteps, static_cast<int>(particleSteps /
                                                                  static_cast<double>(p.particles)));
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < p.steps; ++k) s.step(dt);
        p.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (std::size_t i = 0; i < p.particles; ++i) {
          p.checksum += s.particles().uy[i];
          p.bonds += static_cast<std::size_t>(s.intactBonds(i));
        }
        p.bonds /= 2;  // each intact bond was counted at both ends
        p.contacts = s.contactPairs();
        p.bytesPerParticle = (rss1 - rss0) / static_cast<double>(p.particles);
        if (rep == 0 || p.wall < best.wall) best = p;
      }
      const Point& p = best;
      const double n = static_cast<double>(p.particles);
      std::printf("%10zu %10zu %8zu %7d %8d %10.4f %16.4g %16.4g %11.2f %10.0f %16.8e\n",
                  p.particles, p.bonds, p.contacts, p.threads, p.steps, p.wall,
                  n * p.steps / p.wall, static_cast<double>(p.bonds) * p.steps / p.wall,
                  2.0 * static_cast<double>(p.bonds + p.contacts) / n, p.bytesPerParticle,
                  p.checksum);
      std::fflush(stdout);
      points.push_back(p);
    }
  }

  if (!json.empty()) {
    std::ofstream out(json);
    out << "{\"benchmark\": \"solid\", \"repeats\": " << std::max(1, repeats)
        << ", \"results\": [\n";
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Point& p = points[k];
      const double n = static_cast<double>(p.particles);
      char buf[700];
      std::snprintf(
          buf, sizeof buf,
          "  {\"particles\": %zu, \"bonds\": %zu, \"contacts\": %zu, \"threads\": %d, "
          "\"steps\": %d, \"wall_s\": %.6g, \"particle_steps_per_s\": %.6g, "
          "\"bond_updates_per_s\": %.6g, \"bonds_per_particle\": %.4f, "
          "\"contacts_per_particle\": %.4f, \"neighbours\": %.4f, \"bytes_per_particle\": %.1f, "
          "\"checksum\": %.10e}%s\n",
          p.particles, p.bonds, p.contacts, p.threads, p.steps, p.wall, n * p.steps / p.wall,
          static_cast<double>(p.bonds) * p.steps / p.wall, 2.0 * static_cast<double>(p.bonds) / n,
          2.0 * static_cast<double>(p.contacts) / n,
          2.0 * static_cast<double>(p.bonds + p.contacts) / n, p.bytesPerParticle, p.checksum,
          k + 1 < points.size() ? "," : "");
      out << buf;
    }
    out << "]}\n";
    if (!out) {
      std::fprintf(stderr, "bench_solid: cannot write %s\n", json.c_str());
      return 1;
    }
  }
  return 0;
}
