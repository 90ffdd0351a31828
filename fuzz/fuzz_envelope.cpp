// libFuzzer target: one frame off the wire, through exactly what a receiver does with it —
// readBulk() (the in-place reader of InterfaceState/InterfaceForces) or decodeEnvelope() (size
// limit, protobuf parse), then the checks the coupler and the participants run on its body
// (InterfaceState, InterfaceForces against the state's ids, the Welcome's schedule). A refusal
// is a CouplingError; anything else (a crash, a sanitizer report, another exception, a message
// that does not survive a re-encode, bytes readBulk accepts but reads otherwise than protobuf,
// or an in-place re-encode that is not protobuf's bytes) is a finding.
#include <google/protobuf/io/coded_stream.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <string>

#include "Channel.hpp"
#include "InterfaceData.hpp"
#include "InterfaceWire.hpp"
#include "Messages.hpp"
#include "Protocol.hpp"

using namespace sphdem::coupling;
using google::protobuf::io::CodedOutputStream;

namespace {

void checkBody(const v1::Envelope& e) {
  (void)bodyName(e);
  switch (e.body_case()) {
    case v1::Envelope::kState: {
      InterfaceState s;
      fromMessage(e.state(), s);
      validate(s, "solid (fuzz)");
      // A fluid that answers with the state's own ids must pass the forces check.
      InterfaceForces f;
      f.window = s.window;
      f.ids = s.ids;
      f.fx = s.x;
      f.fy = s.y;
      validate(f, s.ids, "fluid (fuzz)");
      break;
    }
    case v1::Envelope::kForces: {
      InterfaceForces f;
      fromMessage(e.forces(), f);
      const std::vector<std::int64_t> expected{1, 2, 3};
      try {
        validate(f, expected, "fluid (fuzz)");
      } catch (const CouplingError&) {
      }
      validate(f, f.ids, "fluid (fuzz)");
      break;
    }
    case v1::Envelope::kWelcome: {
      const auto& w = e.welcome();
      validate(WindowSchedule{w.window_size(), w.start_time(), w.end_time(), w.windows(),
                              w.scheme(), w.timeout_s(), w.heartbeat_interval_s()},
               "coupler (fuzz)");
      break;
    }
    default:
      break;
  }
}

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "readBulk disagrees with protobuf: %s\n", what);
  std::abort();
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Repeated>
bool sameArray(const DoubleArray& a, const Repeated& r) {
  if (a.size() != static_cast<std::size_t>(r.size())) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!sameBits(a[k], r.Get(static_cast<int>(k)))) return false;
  return true;
}

/// The encoder's bytes for `b`'s fields, which must be the same with a memo that is empty,
/// holds another message's ids (kept from the last input) or holds these ids (a second call).
template <class View>
std::string encoded(const BulkMessage& b, const BulkScalars& s, const View& v) {
  static IdsMemo memo;  // as a Channel keeps it, across messages
  // The encoder checks the values as it copies them: its answer must be validateValues()'.
  bool valuesValid = true;
  try {
    validateValues(v, "the fuzzer");
  } catch (const CouplingError&) {
    valuesValid = false;
  }
  auto write = [&](IdsMemo* m) {
    BulkEncoder enc(b.protocolVersion, b.sequence, s, v, m);
    std::string out(enc.size(), '\0');
    if (enc.write(out.data()) != valuesValid)
      finding("the encoder's value check disagrees with validateValues()");
    return out;
  };
  const std::string plain = write(nullptr);
  if (write(&memo) != plain || write(&memo) != plain)
    finding("the encoder writes other bytes with an ids memo");
  return plain;
}

/// Bytes readBulk accepted: protobuf must parse them to the same message, and encoding that
/// message in place must give protobuf's own bytes for it.
void checkBulkAgainstProtobuf(const BulkMessage& b, const v1::Envelope& e) {
  if (b.protocolVersion != e.protocol_version() || b.sequence != e.sequence())
    finding("version or sequence");
  if (b.body != static_cast<int>(e.body_case())) finding("body");
  std::string mine;
  if (e.has_state()) {
    const auto& m = e.state();
    const BulkScalars& s = b.scalars;
    if (s.window != m.window() || !sameBits(s.time, m.time()) ||
        s.finalWindow != m.final_window() || !sameBits(s.computeSeconds, m.compute_s()) ||
        !sameBits(s.waitSeconds, m.wait_s()) || s.iteration != m.iteration() ||
        s.windowEnd != m.window_end())
      finding("state scalars");
    if (!std::equal(b.ids.begin(), b.ids.end(), m.ids().begin(), m.ids().end()))
      finding("state ids");
    if (!sameArray(b.arrays[0], m.x()) || !sameArray(b.arrays[1], m.y()) ||
        !sameArray(b.arrays[2], m.vx()) || !sameArray(b.arrays[3], m.vy()) ||
        !sameArray(b.arrays[4], m.radius()))
      finding("state arrays");
    const InterfaceStateView v = b.stateView();
    if (v.x.size() != v.ids.size() || v.y.size() != v.ids.size() || v.vx.size() != v.ids.size() ||
        v.vy.size() != v.ids.size() || v.radius.size() != v.ids.size())
      return;  // the encoder is only given equal lengths (validate() comes first)
    mine = encoded(b, s, v);
  } else {
    const auto& m = e.forces();
    const BulkScalars& s = b.scalars;
    if (s.window != m.window() || !sameBits(s.time, m.time()) ||
        s.finalWindow != m.final_window() || !sameBits(s.reactionX, m.reaction_x()) ||
        !sameBits(s.reactionY, m.reaction_y()) || !sameBits(s.computeSeconds, m.compute_s()) ||
        !sameBits(s.waitSeconds, m.wait_s()) || s.iteration != m.iteration())
      finding("forces scalars");
    if (!std::equal(b.ids.begin(), b.ids.end(), m.ids().begin(), m.ids().end()))
      finding("forces ids");
    if (!sameArray(b.arrays[0], m.fx()) || !sameArray(b.arrays[1], m.fy()))
      finding("forces arrays");
    const InterfaceForcesView v = b.forcesView();
    if (v.fx.size() != v.ids.size() || v.fy.size() != v.ids.size()) return;
    mine = encoded(b, s, v);
  }
  // The encoder pads the sequence (kSequenceBytes, for a relay's restamp in place); protobuf
  // must read its bytes as the same message, and with the sequence written shortest they must
  // be protobuf's own.
  v1::Envelope back;
  if (!back.ParseFromString(mine) || back.SerializeAsString() != e.SerializeAsString())
    finding("protobuf reads the in-place encoding otherwise");
  BulkMessage again;
  if (!readBulk(mine.data(), mine.size(), again)) finding("readBulk refuses the encoder's bytes");
  std::string shortest = mine;
  if (again.sequenceBytes > 0) {
    std::uint8_t v[10];
    const std::size_t width = CodedOutputStream::VarintSize64(again.sequence);
    (void)writePaddedVarint(v, width, again.sequence);
    shortest = mine.substr(0, again.sequenceAt) + std::string(reinterpret_cast<char*>(v), width) +
               mine.substr(again.sequenceAt + again.sequenceBytes);
  }
  if (shortest != e.SerializeAsString()) finding("the in-place encoding differs from protobuf's");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  BulkMessage bulk;
  const bool inPlace = size <= kMaxMessageBytes && readBulk(data, size, bulk);
  if (size <= kMaxMessageBytes) {
    // With the ids memo a Channel keeps (here holding the last accepted input's ids, then,
    // read again, these bytes' own), the answer must be the same.
    static IdsMemo memo;
    for (int pass = 0; pass < 2; ++pass) {
      BulkMessage withMemo;
      const bool ok = readBulk(data, size, withMemo, &memo);
      if (ok != inPlace) finding("readBulk answers otherwise with an ids memo");
      if (ok && !std::equal(withMemo.ids.begin(), withMemo.ids.end(), bulk.ids.begin(),
                            bulk.ids.end()))
        finding("readBulk reads other ids with an ids memo");
    }
  }
  v1::Envelope e;
  try {
    decodeEnvelope(data, size, "the fuzzer", e);
  } catch (const CouplingError&) {
    if (inPlace) finding("readBulk accepted bytes protobuf refuses");
    return 0;  // refused by name: the expected outcome for most inputs
  }
  if (inPlace) checkBulkAgainstProtobuf(bulk, e);
  // What parsed must re-encode and parse again (the coupler relays what it received).
  std::string again;
  if (!e.SerializeToString(&again)) {
    std::fprintf(stderr, "a parsed Envelope does not serialise\n");
    std::abort();
  }
  v1::Envelope back;
  try {
    decodeEnvelope(again.data(), again.size(), "the fuzzer (re-encoded)", back);
  } catch (const CouplingError& err) {
    std::fprintf(stderr, "a re-encoded Envelope is refused: %s\n", err.what());
    std::abort();
  }
  try {
    checkBody(e);
  } catch (const CouplingError&) {
  }
  return 0;
}
