#include "Replay.hpp"

#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <spdlog/spdlog.h>

#include "Channel.hpp"
#include "Coupler.hpp"
#include "Messages.hpp"
#include "common/output/FrameWriter.hpp"

namespace sphdem::coupling {
namespace {

using Clock = std::chrono::steady_clock;

std::string windowGroup(std::uint64_t n) {
  char name[40];
  std::snprintf(name, sizeof name, "/messages/w%06llu/", static_cast<unsigned long long>(n));
  return name;
}

std::vector<double> readOrThrow(const std::string& path, const std::string& dataset) {
  try {
    return output::readDataset(path, dataset);
  } catch (const std::exception&) {
    throw CouplingError("replay: " + path + " has no dataset '" + dataset +
                        "': replay needs a record made with [coupling] record_messages = true, "
                        "of a run that reached this window");
  }
}

std::optional<double> attribute(const std::string& path, const char* name) {
  try {
    return output::readAttribute(path, "/windows", name);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string stringAttribute(const std::string& path, const char* name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return "";
  std::string out;
  hid_t a = H5Aopen_by_name(f, "/windows", name, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    hid_t t = H5Aget_type(a);
    if (H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
      std::vector<char> buf(H5Tget_size(t) + 1, '\0');
      if (H5Aread(a, t, buf.data()) >= 0) out = buf.data();
    }
    H5Tclose(t);
    H5Aclose(a);
  }
  H5Fclose(f);
  return out;
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool bitwiseEqual(double a, double b) {
  std::uint64_t ua, ub;
  std::memcpy(&ua, &a, sizeof a);
  std::memcpy(&ub, &b, sizeof b);
  return ua == ub;
}

}  // namespace

RecordedRun RecordedRun::open(const std::string& path) {
  RecordedRun r;
  r.path = path;
  auto times = readOrThrow(path, "/windows/time");
  auto ws = attribute(path, "window_size");
  if (!ws || !(*ws > 0))
    throw CouplingError("replay: " + path + " has no attribute window_size on /windows: not a "
                        "coupling record");
  r.windowSize = *ws;
  r.times = times;
  auto windows = attribute(path, "windows");
  auto start = attribute(path, "start_time");
  auto end = attribute(path, "end_time");
  auto messages = attribute(path, "record_messages");
  if (messages && *messages == 0)
    throw CouplingError("replay: " + path + " was recorded with record_messages = false: rerun "
                        "the case with [coupling] record_messages = true to replay it");
  r.startTime = start ? *start : (times.empty() ? 0.0 : times.front());
  // Records of runs that ended early hold fewer windows than scheduled: replay what is there.
  r.windows = times.size();
  if (windows && static_cast<std::uint64_t>(*windows) < r.windows)
    r.windows = static_cast<std::uint64_t>(*windows);
  r.endTime = end && windows && static_cast<std::uint64_t>(*windows) == r.windows
                  ? *end
                  : r.startTime + static_cast<double>(r.windows) * r.windowSize;
  if (r.windows == 0) throw CouplingError("replay: " + path + " records no window");
  r.caseHash = stringAttribute(path, "case_hash");
  r.scheme = stringAttribute(path, "scheme");
  if (r.scheme.empty()) r.scheme = "serial_explicit";  // records from before the schemes
  readOrThrow(path, windowGroup(0) + "state/x");  // messages are there
  return r;
}

InterfaceState RecordedRun::state(std::uint64_t n) const {
  std::string g = windowGroup(n);
  InterfaceState s;
  s.window = n;
  s.time = n < times.size() ? times[n] : startTime + static_cast<double>(n) * windowSize;
  auto ids = readOrThrow(path, g + "state/ids");
  s.ids.assign(ids.begin(), ids.end());
  s.x = readOrThrow(path, g + "state/x");
  s.y = readOrThrow(path, g + "state/y");
  s.vx = readOrThrow(path, g + "state/vx");
  s.vy = readOrThrow(path, g + "state/vy");
  s.radius = readOrThrow(path, g + "state/radius");
  s.finalWindow = n + 1 == windows;
  return s;
}

InterfaceForces RecordedRun::forces(std::uint64_t n) const {
  std::string g = windowGroup(n);
  InterfaceForces f;
  f.window = n;
  f.time = n < times.size() ? times[n] : startTime + static_cast<double>(n) * windowSize;
  auto ids = readOrThrow(path, g + "state/ids");  // the coupler checked forces ids == state ids
  f.ids.assign(ids.begin(), ids.end());
  f.fx = readOrThrow(path, g + "forces/fx");
  f.fy = readOrThrow(path, g + "forces/fy");
  auto reaction = readOrThrow(path, g + "forces/reaction");
  if (reaction.size() == 2) {
    f.reactionX = reaction[0];
    f.reactionY = reaction[1];
  }
  f.finalWindow = n + 1 == windows;
  return f;
}

std::string ReplayResult::verdict(Role side) const {
  std::string what = side == Role::Solid ? "state" : "forces";
  std::string head = "replay: " + std::to_string(windows) + " windows, ";
  if (!firstDifference) return head + what + " identical to the record";
  return head + std::to_string(differingWindows) + " differing" +
         (aborted ? " (stopped: the record cannot be applied)" : "") + "; first difference at " +
         *firstDifference;
}

Replay::Replay(ReplayOptions options) : options_(std::move(options)) {
  record_ = RecordedRun::open(options_.recordPath);
  peer_ = roleName(options_.side);
  peerId_ = peer_;
  peerName_ = peer_;
  if (!record_.caseHash.empty() && record_.caseHash != options_.caseHash)
    spdlog::warn("replay: the case file's hash {} differs from the record's {}: the {} must be "
                 "started with this case file; results may differ if its physics changed",
                 options_.caseHash, record_.caseHash, peer_);
}

Replay::~Replay() = default;

void Replay::stop(const std::string& reason) noexcept {
  if (!channel_) return;
  try {
    v1::Envelope e;
    e.mutable_stop()->set_reason(reason);
    channel_->send(e, peerId_, /*dontWait=*/true);
  } catch (...) {
  }
}

void Replay::receive(int expected, const char* what, void* out) {
  auto* received = static_cast<Received*>(out);
  const auto timeout = std::chrono::milliseconds(
      static_cast<long long>(std::llround(options_.timeoutSeconds * 1000.0)));
  auto deadline = Clock::now() + timeout;
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0)
      throw PeerError("replay: no " + std::string(what) + " from the " + peer_ + " (" +
                      peerName_ + ") and no heartbeat within " +
                      formatSeconds(options_.timeoutSeconds) + " s: it is dead or hung");
    auto r = channel_->receive(left);
    if (!r) continue;
    auto& e = r->envelope;
    if (r->from != peerId_) {
      // Someone else (the real other side, by mistake): refuse it, go on.
      v1::Envelope no;
      no.mutable_error()->set_participant("coupler");
      no.mutable_error()->set_reason("this coupler is replaying a record for the " + peer_ +
                                     " alone; the " + r->from + " is played from the record");
      try {
        channel_->send(no, r->from, true);
      } catch (...) {
      }
      spdlog::warn("replay: refused a {} from the '{}' (replaying for the {} only)", bodyName(e),
                   r->from, peer_);
      continue;
    }
    if (e.protocol_version() != kProtocolVersion)
      throw CouplingError("replay: the " + peer_ + " sent protocol version " +
                          std::to_string(e.protocol_version()) + ", expected " +
                          std::to_string(kProtocolVersion));
    if (e.body_case() == v1::Envelope::kError)
      throw PeerError("replay: the " + peer_ + " (" + e.error().participant() +
                      ") failed: " + e.error().reason());
    if (e.body_case() == v1::Envelope::kHeartbeat) {
      deadline = Clock::now() + timeout;
      continue;
    }
    if (static_cast<int>(e.body_case()) != expected)
      throw CouplingError("replay: expected " + std::string(what) + " from the " + peer_ +
                          ", got " + bodyName(e) + " (messages out of order)");
    *received = std::move(*r);
    return;
  }
}

void Replay::handshake() {
  const auto timeout = std::chrono::milliseconds(
      static_cast<long long>(std::llround(options_.connectTimeoutSeconds * 1000.0)));
  auto deadline = Clock::now() + timeout;
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    auto r = channel_->receive(std::max(left, std::chrono::milliseconds(0)));
    if (!r)
      throw PeerError("replay: no Hello from the " + peer_ + " within " +
                      formatSeconds(options_.connectTimeoutSeconds) + " s at " +
                      options_.endpoint + ": did it start, with the same case and --out?");
    const auto& e = r->envelope;
    auto refuse = [&](const std::string& why, bool fatal) {
      v1::Envelope no;
      no.mutable_error()->set_participant("coupler");
      no.mutable_error()->set_reason(why);
      try {
        channel_->send(no, r->from, true);
      } catch (...) {
      }
      if (fatal) throw CouplingError("replay: refused the " + r->from + ": " + why);
      spdlog::warn("replay: refused the '{}': {}", r->from, why);
    };
    if (!routingIdIsFor(r->from, options_.side)) {
      refuse("this coupler is replaying a record for the " + peer_ + " alone", false);
      continue;
    }
    peerId_ = r->from;  // "solid" or "solid.<suffix>" (Protocol.hpp)
    if (e.protocol_version() != kProtocolVersion)
      refuse("protocol version " + std::to_string(e.protocol_version()) +
             " is not supported; this coupler speaks version " + std::to_string(kProtocolVersion),
             true);
    if (e.body_case() != v1::Envelope::kHello)
      refuse("the first message must be Hello, got " + bodyName(e), true);
    const auto& h = e.hello();
    v1::Role want = options_.side == Role::Solid ? v1::ROLE_SOLID : v1::ROLE_FLUID;
    if (h.role() != want) refuse("role does not match the connection's routing id", true);
    if (h.case_hash() != options_.caseHash)
      refuse("case hash " + h.case_hash() + " differs from the coupler's " + options_.caseHash +
                 ": start it with the case file given to the replay",
             true);
    peerName_ = h.participant();
    spdlog::info("replay: {} connected as the {} ({})", h.participant(), peer_, h.program());
    break;
  }
  v1::Envelope e;
  auto* w = e.mutable_welcome();
  w->set_window_size(record_.windowSize);
  w->set_start_time(record_.startTime);
  w->set_end_time(record_.endTime);
  w->set_windows(record_.windows);
  w->set_scheme("serial_explicit");
  w->set_timeout_s(options_.timeoutSeconds);
  w->set_heartbeat_interval_s(options_.heartbeatSeconds);
  channel_->send(e, peerId_);
}

bool Replay::same(double want, double got) const {
  if (options_.tolerance <= 0) return bitwiseEqual(want, got);
  if (bitwiseEqual(want, got)) return true;
  return std::abs(want - got) <= options_.tolerance * std::max(std::abs(want), std::abs(got));
}

void Replay::runSolidWindow(std::uint64_t n, ReplayResult& r) {
  Received in;
  receive(v1::Envelope::kState, "InterfaceState", &in);
  InterfaceState got = in.toState();
  if (got.window != n)
    throw CouplingError("replay: InterfaceState from the solid is for window " +
                        std::to_string(got.window) + ", expected " + std::to_string(n));
  validate(got, "solid (" + peerName_ + ")");
  InterfaceState want = record_.state(n);
  std::optional<std::string> diff;
  auto note = [&](const char* field, std::size_t k, double a, double b) {
    if (!diff)
      diff = "window " + std::to_string(n) + ", field " + field + ", id " +
             std::to_string(k < want.ids.size() ? want.ids[k] : got.ids[k]) + ": " + number(a) +
             " vs " + number(b);
  };
  bool idsDiffer = got.ids != want.ids;
  if (idsDiffer) {
    if (got.size() != want.size()) {
      diff = "window " + std::to_string(n) + ", field ids: " + std::to_string(want.size()) +
             " interface particles recorded vs " + std::to_string(got.size()) + " sent";
    } else {
      for (std::size_t k = 0; k < want.size(); ++k)
        if (got.ids[k] != want.ids[k]) {
          diff = "window " + std::to_string(n) + ", field ids, index " + std::to_string(k) +
                 ": " + std::to_string(want.ids[k]) + " vs " + std::to_string(got.ids[k]);
          break;
        }
    }
  } else {
    const std::pair<const char*, std::pair<const std::vector<double>*, const std::vector<double>*>>
        fields[] = {{"x", {&want.x, &got.x}},   {"y", {&want.y, &got.y}},
                    {"vx", {&want.vx, &got.vx}}, {"vy", {&want.vy, &got.vy}},
                    {"radius", {&want.radius, &got.radius}}};
    for (const auto& [name, v] : fields)
      for (std::size_t k = 0; k < want.size() && !diff; ++k)
        if (!same((*v.first)[k], (*v.second)[k])) note(name, k, (*v.first)[k], (*v.second)[k]);
  }
  if (diff) {
    ++r.differingWindows;
    if (!r.firstDifference) {
      r.firstDifference = diff;
      spdlog::warn("replay: first difference at {}", *diff);
    }
  }
  if (idsDiffer) {
    r.aborted = true;
    throw CouplingError("replay: the solid's interface ids differ from the record at " + *diff +
                        ": the recorded forces cannot be applied");
  }
  InterfaceForces f = record_.forces(n);
  v1::Envelope out;
  toMessage(f, *out.mutable_forces());
  channel_->send(out, peerId_);
}

void Replay::runFluidWindow(std::uint64_t n, ReplayResult& r) {
  InterfaceState s = record_.state(n);
  v1::Envelope out;
  toMessage(s, *out.mutable_state());
  channel_->send(out, peerId_);
  Received in;
  receive(v1::Envelope::kForces, "InterfaceForces", &in);
  InterfaceForces got = in.toForces();
  if (got.window != n)
    throw CouplingError("replay: InterfaceForces from the fluid is for window " +
                        std::to_string(got.window) + ", expected " + std::to_string(n));
  validate(got, s.ids, "fluid (" + peerName_ + ")");
  InterfaceForces want = record_.forces(n);
  std::optional<std::string> diff;
  const std::pair<const char*, std::pair<const std::vector<double>*, const std::vector<double>*>>
      fields[] = {{"fx", {&want.fx, &got.fx}}, {"fy", {&want.fy, &got.fy}}};
  for (const auto& [name, v] : fields)
    for (std::size_t k = 0; k < want.size() && !diff; ++k)
      if (!same((*v.first)[k], (*v.second)[k]))
        diff = "window " + std::to_string(n) + ", field " + name + ", id " +
               std::to_string(want.ids[k]) + ": " + number((*v.first)[k]) + " vs " +
               number((*v.second)[k]);
  if (!diff && !same(want.reactionX, got.reactionX))
    diff = "window " + std::to_string(n) + ", field reaction_x: " + number(want.reactionX) +
           " vs " + number(got.reactionX);
  if (!diff && !same(want.reactionY, got.reactionY))
    diff = "window " + std::to_string(n) + ", field reaction_y: " + number(want.reactionY) +
           " vs " + number(got.reactionY);
  if (diff) {
    ++r.differingWindows;
    if (!r.firstDifference) {
      r.firstDifference = diff;
      spdlog::warn("replay: first difference at {}", *diff);
    }
  }
}

void Replay::farewell() {
  Received goodbye;
  receive(v1::Envelope::kGoodbye, "Goodbye", &goodbye);
}

ReplayResult Replay::run() {
  ReplayResult result;
  // The replay plays the serial order: window n's recorded state, then its recorded forces.
  // That is what the fluid saw in either explicit scheme; the solid of a parallel run got
  // F_n-1 in window n, and a side of an implicit run saw iterations, which are not recorded.
  const bool playable = record_.scheme == "serial_explicit" ||
                        (record_.scheme == "parallel_explicit" && options_.side == Role::Fluid);
  if (!playable)
    throw CouplingError("replay: " + options_.recordPath + " was recorded with scheme \"" +
                        record_.scheme + "\"; the replay plays serial_explicit records (and "
                        "parallel_explicit ones for the fluid)");
  try {
    channel_ = std::make_unique<Channel>(Channel::Kind::Router, options_.endpoint);
    spdlog::info("replay of {} for the {}: listening at {}, {} windows of {} s",
                 options_.recordPath, peer_, options_.endpoint, record_.windows,
                 record_.windowSize);
    handshake();
    for (std::uint64_t n = 0; n < record_.windows; ++n) {
      if (options_.side == Role::Solid)
        runSolidWindow(n, result);
      else
        runFluidWindow(n, result);
      result.windows = n + 1;
    }
    farewell();
  } catch (const std::exception& e) {
    stop(e.what());
    if (result.aborted) return result;
    throw;
  }
  return result;
}

}  // namespace sphdem::coupling
