// libFuzzer target: one frame off the wire, through exactly what a receiver does with it —
// decodeEnvelope() (size limit, protobuf parse), then the checks the coupler and the
// participants run on its body (InterfaceState, InterfaceForces against the state's ids, the
// Welcome's schedule). A refusal is a CouplingError; anything else (a crash, a sanitizer
// report, another exception, a message that does not survive a re-encode) is a finding.
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>

#include "Channel.hpp"
#include "InterfaceData.hpp"
#include "Messages.hpp"
#include "Protocol.hpp"

using namespace sphdem::coupling;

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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  v1::Envelope e;
  try {
    decodeEnvelope(data, size, "the fuzzer", e);
  } catch (const CouplingError&) {
    return 0;  // refused by name: the expected outcome for most inputs
  }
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
