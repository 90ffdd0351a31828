// bench_exchange: the cost of one coupling window's exchange with zero compute, beside a raw
// ZeroMQ round trip of the same bytes along the same path.
//
// Coupled: a real hub (Coupler) and two real Participants, each in its own thread with its own
// ZeroMQ context, over ipc in a temporary directory. The solid times each window from the
// start of writeState() to the return of readForces(): solid -> coupler -> fluid -> coupler ->
// solid, with every encoding, decoding, check and copy the library does.
//
// Raw: the same threads and sockets (DEALER solid, ROUTER hub, DEALER fluid), the hub relaying
// the received frames unchanged, the solid and the fluid sending byte buffers of exactly the
// coupled path's Envelope sizes with zmq_send. This is the floor the transport sets.
//
// Per size, raw and coupled blocks alternate --repeats times; each block's windows after
// --warmup give a median and a p90; the block with the lowest median is reported for each
// (the machine may be shared: the best block is the least disturbed one).
// With --cpu K every thread runs on CPU K, as run_coupled.sh places the three processes when each
// runs one thread (the serial scheme runs one side at a time).
//   bench_exchange [--sizes 100,1000,10000,100000] [--windows 0] [--repeats 3] [--cpu K] [--json F]
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "Channel.hpp"
#include "Coupler.hpp"
#include "InterfaceWire.hpp"
#include "Messages.hpp"
#include "Participant.hpp"
#include "Protocol.hpp"
#include "coupling.pb.h"

using namespace sphdem::coupling;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// A solid interface of n particles: ids as a solid of ~10 n particles numbers its surface.
InterfaceState makeState(std::size_t n) {
  InterfaceState s;
  s.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = static_cast<double>(k);
    s.ids[k] = static_cast<std::int64_t>(10 * k + 3);
    s.x[k] = 0.5 + 1e-3 * std::sin(a);
    s.y[k] = 0.1 + 1e-3 * a / static_cast<double>(n);
    s.vx[k] = 1e-3 * std::cos(a);
    s.vy[k] = -2e-4 * std::sin(0.5 * a);
    s.radius[k] = 5e-4;
  }
  return s;
}

InterfaceForces makeForces(const InterfaceState& s) {
  InterfaceForces f;
  f.ids = s.ids;
  f.fx.resize(s.size());
  f.fy.resize(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    f.fx[k] = 0.25 + 1e-3 * s.x[k];
    f.fy[k] = -0.5 + 1e-3 * s.y[k];
    f.reactionX -= f.fx[k];
    f.reactionY -= f.fy[k];
  }
  return f;
}

/// The bytes the coupled path puts on the wire for one message (an Envelope as Channel sends
/// it: BulkEncoder, with a version, a padded sequence number and the timing fields set).
template <class View>
std::string wire(BulkScalars sc, const View& v) {
  sc.window = 1;
  sc.computeSeconds = 1e-3;
  sc.waitSeconds = 1e-3;
  BulkEncoder e(kProtocolVersion, 1000000, sc, v);
  std::string out(e.size(), '\0');
  (void)e.write(out.data());
  return out;
}
std::string wireState(const InterfaceState& s) {
  BulkScalars sc;
  sc.time = s.time;
  return wire(sc, view(s));
}
std::string wireForces(const InterfaceForces& f) {
  BulkScalars sc;
  sc.time = f.time;
  sc.reactionX = f.reactionX;
  sc.reactionY = f.reactionY;
  return wire(sc, view(f));
}

struct Stats {
  double median = 0, p90 = 0, mean = 0, min = 0;
  std::size_t samples = 0;
};

Stats statsOf(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {  // nearest-rank quantile
    auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
    return v[std::min(k, v.size() - 1)];
  };
  s.median = at(0.5);
  s.p90 = at(0.9);
  s.min = v.front();
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  s.samples = v.size();
  return s;
}

// ---------------------------------------------------------------------------------------------
// Raw relay: solid DEALER -> hub ROUTER -> fluid DEALER -> hub ROUTER -> solid DEALER.

void rawHub(const std::string& endpoint, std::size_t windows, std::promise<void> bound) {
  zmq::context_t ctx(1);
  zmq::socket_t router(ctx, zmq::socket_type::router);
  router.set(zmq::sockopt::router_mandatory, 1);
  router.bind(endpoint);
  bound.set_value();
  auto recvPair = [&](zmq::message_t& id, zmq::message_t& body) {
    (void)router.recv(id);
    (void)router.recv(body);
  };
  // Both say hello before any relay, as in the real handshake.
  zmq::message_t id, body;
  for (int k = 0; k < 2; ++k) recvPair(id, body);
  for (const char* peer : {"fluid", "solid"}) {
    router.send(zmq::buffer(std::string(peer)), zmq::send_flags::sndmore);
    router.send(zmq::str_buffer("go"));
  }
  for (std::size_t w = 0; w < windows; ++w) {
    recvPair(id, body);  // state from the solid
    router.send(zmq::str_buffer("fluid"), zmq::send_flags::sndmore);
    router.send(body, zmq::send_flags::none);
    recvPair(id, body);  // forces from the fluid
    router.send(zmq::str_buffer("solid"), zmq::send_flags::sndmore);
    router.send(body, zmq::send_flags::none);
  }
}

void rawPeer(zmq::context_t& ctx, zmq::socket_t& s, const std::string& endpoint,
             const char* identity) {
  s = zmq::socket_t(ctx, zmq::socket_type::dealer);
  s.set(zmq::sockopt::routing_id, identity);
  s.connect(endpoint);
  s.send(zmq::str_buffer("hello"));
  zmq::message_t go;
  (void)s.recv(go);
}

std::vector<double> rawBlock(const std::string& endpoint, const std::string& stateBytes,
                             const std::string& forcesBytes, std::size_t windows) {
  std::promise<void> bound;
  auto ready = bound.get_future();
  std::thread hub(rawHub, endpoint, windows, std::move(bound));
  ready.wait();
  std::thread fluid([&] {
    zmq::context_t ctx(1);
    zmq::socket_t s;
    rawPeer(ctx, s, endpoint, "fluid");
    zmq::message_t in;
    for (std::size_t w = 0; w < windows; ++w) {
      (void)s.recv(in);
      s.send(zmq::buffer(forcesBytes));
    }
  });
  std::vector<double> times;
  times.reserve(windows);
  {
    zmq::context_t ctx(1);
    zmq::socket_t s;
    rawPeer(ctx, s, endpoint, "solid");
    zmq::message_t in;
    for (std::size_t w = 0; w < windows; ++w) {
      const auto t0 = Clock::now();
      s.send(zmq::buffer(stateBytes));
      (void)s.recv(in);
      times.push_back(secondsSince(t0));
    }
  }
  fluid.join();
  hub.join();
  return times;
}

// ---------------------------------------------------------------------------------------------
// Coupled: Coupler + fluid Participant + solid Participant.

std::vector<double> coupledBlock(const std::string& endpoint, const InterfaceState& state,
                                 const InterfaceForces& forcesTemplate, std::size_t windows,
                                 double timeout) {
  const double windowSize = 1e-3;
  CouplerOptions co;
  co.endpoint = endpoint;
  co.caseHash = "bench_exchange";
  co.windowSize = windowSize;
  co.endTime = windowSize * static_cast<double>(windows);
  co.timeoutSeconds = timeout;
  co.connectTimeoutSeconds = timeout;
  auto hub = std::async(std::launch::async, [co] {
    Coupler c(co);
    c.run();
  });
  auto options = [&](Role role) {
    ParticipantOptions o;
    o.name = std::string("bench_") + roleName(role);
    o.role = role;
    o.endpoint = endpoint;
    o.caseHash = co.caseHash;
    o.timeoutSeconds = timeout;
    o.connectTimeoutSeconds = timeout;
    o.program = "bench_exchange";
    return o;
  };
  auto fluid = std::async(std::launch::async, [&] {
    Participant p(options(Role::Fluid));
    p.initialize();
    InterfaceForces f = forcesTemplate;
    InterfaceState s;
    while (p.isCouplingOngoing()) {
      p.readState(s);  // into last window's arrays, as fluid_sph does
      f.ids = s.ids;   // zero compute: the template's forces on the state's ids
      p.advance(p.maxTimeStepSize());
      p.writeForces(f);
    }
    p.finalize();
  });
  std::vector<double> times;
  times.reserve(windows);
  {
    Participant p(options(Role::Solid));
    p.initialize();
    InterfaceForces f;
    while (p.isCouplingOngoing()) {
      const auto t0 = Clock::now();
      p.writeState(state);
      p.readForces(f);  // into last window's arrays, as solid_dem does
      times.push_back(secondsSince(t0));
      p.advance(p.maxTimeStepSize());
    }
    p.finalize();
  }
  fluid.get();
  hub.get();
  return times;
}

// ---------------------------------------------------------------------------------------------
// Where the coupled path's time goes, one thread: each step of a message's life, best of
// several trials (seconds per call).

struct Codec {
  double encodeState = 0, decodeState = 0, validateState = 0;
  double encodeForces = 0, decodeForces = 0, validateForces = 0;
};

template <class F>
double bestTime(F&& f, std::size_t n) {
  const int calls = static_cast<int>(std::clamp<std::size_t>(2000000 / (n + 1), 3, 2000));
  double best = 1e30;
  for (int trial = 0; trial < 5; ++trial) {
    const auto t0 = Clock::now();
    for (int c = 0; c < calls; ++c) f();
    best = std::min(best, secondsSince(t0) / calls);
  }
  return best;
}

Codec measureCodec(const InterfaceState& state, const InterfaceForces& forces) {
  Codec c;
  const std::size_t n = state.size();
  std::string buf;
  BulkScalars scalars;
  scalars.window = 1;
  scalars.time = 0.5;
  // As a Channel does each window: the ids those of the last window (IdsMemo), so they are
  // compared rather than encoded or decoded; the copy out goes into last window's struct.
  IdsMemo sent, received;
  // Encode as Channel::sendState does: the arrays where they are, straight into the bytes.
  c.encodeState = bestTime(
      [&] {
        BulkEncoder e(kProtocolVersion, 1000000, scalars, view(state), &sent);
        buf.resize(e.size());
        e.write(buf.data());
      },
      n);
  const std::string stateWire = buf;
  // Decode as Channel::receive and Participant::readState do: read in place, copy out once.
  InterfaceState stateOut;
  c.decodeState = bestTime(
      [&] {
        BulkMessage b;
        if (!readBulk(stateWire.data(), stateWire.size(), b, &received)) std::abort();
        if (!copyArraysChecked(b.stateView(), stateOut)) std::abort();
      },
      n);
  c.validateState = bestTime([&] { validate(state, "bench"); }, n);
  c.encodeForces = bestTime(
      [&] {
        BulkEncoder e(kProtocolVersion, 1000000, scalars, view(forces), &sent);
        buf.resize(e.size());
        e.write(buf.data());
      },
      n);
  const std::string forcesWire = buf;
  InterfaceForces forcesOut;
  c.decodeForces = bestTime(
      [&] {
        BulkMessage b;
        if (!readBulk(forcesWire.data(), forcesWire.size(), b, &received)) std::abort();
        if (!copyArraysChecked(b.forcesView(), forcesOut)) std::abort();
      },
      n);
  c.validateForces = bestTime([&] { validate(forces, state.ids, "bench"); }, n);
  return c;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "[%.2f, %.2f, %.2f]", a, b, c);
  return buf;
}

struct Result {
  std::size_t n = 0, stateBytes = 0, forcesBytes = 0, windows = 0;
  Stats raw, coupled;
  std::vector<double> rawMedians, coupledMedians;
  Codec codec;
};

std::string jsonStats(const Stats& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "{\"median_s\": %.6e, \"p90_s\": %.6e, \"mean_s\": %.6e, \"min_s\": %.6e, "
                "\"samples\": %zu}",
                s.median, s.p90, s.mean, s.min, s.samples);
  return buf;
}
std::string jsonList(const std::vector<double>& v) {
  std::string out = "[";
  char buf[32];
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%s%.6e", k ? ", " : "", v[k]);
    out += buf;
  }
  return out + "]";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_exchange: coupling exchange per window vs a raw ZeroMQ round trip"};
  std::vector<std::size_t> sizes{100, 1000, 10000, 100000};
  std::size_t windows = 0, warmup = 5;
  int repeats = 3;
  double budget = 1.5;  // seconds of exchange per block when --windows is 0
  double timeout = 60;
  bool codec = true, codecOnly = false;
  std::string json, dir;
  app.add_option("--sizes", sizes, "Interface particle counts")->delimiter(',');
  app.add_option("--windows", windows,
                 "Timed windows per block (0: about --budget seconds, 20 to 2000)");
  app.add_option("--budget", budget, "Seconds of exchange per block when --windows is 0");
  app.add_option("--warmup", warmup, "Untimed windows at the start of each block");
  app.add_option("--repeats", repeats, "Raw and coupled blocks per size (alternating)");
  app.add_option("--timeout", timeout, "Coupling deadline [s]");
  app.add_option("--codec", codec, "Also time encode/decode/validate alone (true/false)");
  app.add_flag("--codec-only", codecOnly, "Only the one-thread codec figures (for profiling)");
  int cpu = -1;
  app.add_option("--cpu", cpu,
                 "Run every thread on this one CPU, as run_coupled.sh places the three processes "
                 "when each runs one thread (default: wherever the kernel puts them)");
  std::string only;
  app.add_option("--only", only, "Run only the raw or only the coupled blocks (for profiling)")
      ->check(CLI::IsMember({"raw", "coupled"}));
  app.add_option("--dir", dir, "Directory for the ipc endpoints (default: a fresh temp dir)");
  app.add_option("--json", json, "Also write the results as JSON here");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);  // the coupler's connection lines
  // The heap policy every Channel sets when it is made, set first so that --codec-only, which
  // makes no Channel, measures under it too.
  keepFreedMemory();

  if (cpu >= 0) {  // before any thread: they all inherit it
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      std::fprintf(stderr, "bench_exchange: cannot run on CPU %d: %s\n", cpu, std::strerror(errno));
      return 2;
    }
  }
  namespace fs = std::filesystem;
  const bool ownDir = dir.empty();
  const fs::path base = ownDir ? fs::temp_directory_path() /
                                     ("sphdem_bench_exchange_" + std::to_string(::getpid()))
                               : fs::path(dir);
  fs::create_directories(base);
  const std::string loadBefore = loadAverage();

  std::printf("%10s %10s %10s %7s %12s %12s %12s %12s %8s %8s\n", "particles", "state_B",
              "forces_B", "windows", "raw_med_us", "raw_p90_us", "coup_med_us", "coup_p90_us",
              "ratio", "ratio90");
  std::vector<Result> results;
  int block = 0;
  for (std::size_t n : sizes) {
    Result r;
    r.n = n;
    const InterfaceState state = makeState(n);
    const InterfaceForces forces = makeForces(state);
    const std::string stateBytes = wireState(state), forcesBytes = wireForces(forces);
    r.stateBytes = stateBytes.size();
    r.forcesBytes = forcesBytes.size();
    if (windows > 0) {
      r.windows = windows;
    } else {
      // A first guess of the coupled window: ~3x the memory traffic at ~1 GB/s, plus latency.
      const double guess = 3 * static_cast<double>(r.stateBytes + r.forcesBytes) / 1e9 + 2e-4;
      r.windows = static_cast<std::size_t>(std::clamp(budget / guess, 20.0, 2000.0));
    }
    const std::size_t total = r.windows + warmup;
    Stats bestRaw, bestCoupled;
    for (int rep = 0; rep < (codecOnly ? 0 : std::max(1, repeats)); ++rep) {
      const std::string rawEp = "ipc://" + (base / ("raw" + std::to_string(block) + ".ipc")).string();
      const std::string cpEp = "ipc://" + (base / ("cp" + std::to_string(block) + ".ipc")).string();
      ++block;
      auto raw = only == "coupled" ? std::vector<double>(total, 1.0)
                                   : rawBlock(rawEp, stateBytes, forcesBytes, total);
      raw.erase(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(warmup));
      auto cp = only == "raw" ? std::vector<double>(total, 1.0)
                              : coupledBlock(cpEp, state, forces, total, timeout);
      cp.erase(cp.begin(), cp.begin() + static_cast<std::ptrdiff_t>(std::min(warmup, cp.size())));
      const Stats sr = statsOf(raw), sc = statsOf(cp);
      r.rawMedians.push_back(sr.median);
      r.coupledMedians.push_back(sc.median);
      if (rep == 0 || sr.median < bestRaw.median) bestRaw = sr;
      if (rep == 0 || sc.median < bestCoupled.median) bestCoupled = sc;
    }
    r.raw = bestRaw;
    r.coupled = bestCoupled;
    if (codec || codecOnly) r.codec = measureCodec(state, forces);
    codec = codec || codecOnly;
    std::printf("%10zu %10zu %10zu %7zu %12.1f %12.1f %12.1f %12.1f %8.2f %8.2f\n", n,
                r.stateBytes, r.forcesBytes, r.windows, 1e6 * r.raw.median, 1e6 * r.raw.p90,
                1e6 * r.coupled.median, 1e6 * r.coupled.p90, r.coupled.median / r.raw.median,
                r.coupled.p90 / r.raw.p90);
    std::fflush(stdout);
    results.push_back(r);
  }
  if (codec) {
    std::printf("\none thread, per call [us]: encode = struct -> bytes (BulkEncoder), decode = bytes"
                " -> struct (readBulk, copyArraysChecked), both checking the values as they copy"
                " them, ids as the last window's (IdsMemo); valid = validate() alone\n"
                "%10s %12s %12s %12s %12s %12s %12s\n",
                "particles", "enc_state", "dec_state", "valid_state", "enc_forces",
                "dec_forces", "valid_forces");
    for (const auto& r : results)
      std::printf("%10zu %12.1f %12.1f %12.1f %12.1f %12.1f %12.1f\n", r.n,
                  1e6 * r.codec.encodeState, 1e6 * r.codec.decodeState,
                  1e6 * r.codec.validateState, 1e6 * r.codec.encodeForces,
                  1e6 * r.codec.decodeForces, 1e6 * r.codec.validateForces);
  }
  const std::string loadAfter = loadAverage();
  std::printf("load average before %s, after %s\n", loadBefore.c_str(), loadAfter.c_str());
  if (ownDir) fs::remove_all(base);

  if (!json.empty()) {
    std::ofstream out(json);
    out << "{\"benchmark\": \"exchange\", \"cpu\": " << cpu << ", \"repeats\": " << std::max(1, repeats)
        << ", \"warmup_windows\": " << warmup << ", \"load_average_before\": " << loadBefore
        << ", \"load_average_after\": " << loadAfter << ",\n \"results\": [\n";
    for (std::size_t k = 0; k < results.size(); ++k) {
      const Result& r = results[k];
      char buf[600];
      std::snprintf(buf, sizeof buf,
                    "  {\"interface_particles\": %zu, \"state_bytes\": %zu, \"forces_bytes\": %zu, "
                    "\"windows\": %zu, \"ratio_median\": %.4f, \"ratio_p90\": %.4f,\n",
                    r.n, r.stateBytes, r.forcesBytes, r.windows, r.coupled.median / r.raw.median,
                    r.coupled.p90 / r.raw.p90);
      out << buf << "   \"raw\": " << jsonStats(r.raw) << ",\n   \"coupled\": "
          << jsonStats(r.coupled) << ",\n   \"raw_block_medians_s\": " << jsonList(r.rawMedians)
          << ", \"coupled_block_medians_s\": " << jsonList(r.coupledMedians);
      if (codec) {
        std::snprintf(buf, sizeof buf,
                      ",\n   \"codec_s\": {\"encode_state\": %.4e, \"decode_state\": %.4e, "
                      "\"validate_state\": %.4e, \"encode_forces\": %.4e, \"decode_forces\": "
                      "%.4e, \"validate_forces\": %.4e}",
                      r.codec.encodeState, r.codec.decodeState, r.codec.validateState,
                      r.codec.encodeForces, r.codec.decodeForces, r.codec.validateForces);
        out << buf;
      }
      out << "}" << (k + 1 < results.size() ? "," : "") << "\n";
    }
    out << "]}\n";
    if (!out) {
      std::fprintf(stderr, "bench_exchange: cannot write %s\n", json.c_str());
      return 1;
    }
  }
  return 0;
}
