// Channel::forward: the relay passes a message's bytes on with a few fields changed; the
// receiver must read the original arrays, the relay's own sequence number and the changed
// fields, exactly as if the relay had encoded the message itself.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "Channel.hpp"
#include "InterfaceData.hpp"
#include "InterfaceWire.hpp"
#include "Messages.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem::coupling;

namespace {

std::optional<Received> receiveWithin(Channel& c, int ms = 3000) {
  return c.receive(std::chrono::milliseconds(ms));
}

/// A hub and its two peers over ipc in a fresh directory (removed after the channels close);
/// the fluid has said hello, so the hub knows its routing id.
struct Relay {
  sphdem::testutil::TempDir dir;
  std::string endpoint;
  Channel hub, solid, fluid;
  explicit Relay(const std::string& name)
      : dir(name),
        endpoint("ipc://" + dir.file("c.sock")),
        hub(Channel::Kind::Router, endpoint),
        solid(Channel::Kind::Dealer, endpoint, "solid"),
        fluid(Channel::Kind::Dealer, endpoint, "fluid") {
    v1::Envelope hello;
    hello.mutable_heartbeat()->set_time(0);
    fluid.send(hello);
    if (!receiveWithin(hub)) throw std::runtime_error("the hub heard no hello");
  }
};

}  // namespace

TEST(Channel, ForwardKeepsTheBytesAndAppliesTheChanges) {
  Relay relay("sphdem_channel");
  Channel &hub = relay.hub, &solid = relay.solid, &fluid = relay.fluid;
  // The hub has sent the fluid two messages before: the forwarded one must carry 3.
  for (int k = 0; k < 2; ++k) {
    v1::Envelope hb;
    hb.mutable_heartbeat()->set_time(0);
    hub.send(hb, "fluid");
    ASSERT_TRUE(receiveWithin(fluid));
  }

  InterfaceState s;
  s.window = 7;
  s.time = 0.25;
  s.ids = {2, 5, 9};
  s.x = {0.1, 0.2, 0.3};
  s.y = {1e-300, -0.0, 4.5};
  s.vx = {1, 2, 3};
  s.vy = {-1, -2, -3};
  s.radius = {1e-3, 2e-3, 3e-3};
  v1::Envelope e;
  toMessage(s, *e.mutable_state());
  e.mutable_state()->set_compute_s(1.5);
  for (int k = 0; k < 4; ++k) {  // the solid's sequence runs ahead of the hub's to the fluid
    v1::Envelope copy = e;
    solid.send(copy);
  }
  std::optional<Received> in;
  for (int k = 0; k < 4; ++k) in = receiveWithin(hub);
  ASSERT_TRUE(in);
  ASSERT_TRUE(in->frame);
  EXPECT_EQ(in->envelope.sequence(), 4u);

  v1::Envelope changes;
  changes.mutable_state()->set_final_window(true);
  EXPECT_TRUE(hub.forward(*in, changes, "fluid"));
  auto out = receiveWithin(fluid);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->envelope.sequence(), 3u);  // the hub's count to the fluid, not the solid's 4
  ASSERT_TRUE(out->envelope.has_state());
  EXPECT_TRUE(out->bulk);  // a plain encoding with a merged tail is read in place
  InterfaceState got = out->toState();
  EXPECT_TRUE(got.finalWindow);
  EXPECT_EQ(got.window, 7u);
  EXPECT_EQ(got.time, 0.25);
  EXPECT_EQ(got.ids, s.ids);
  EXPECT_EQ(got.x, s.x);
  EXPECT_EQ(got.y, s.y);
  EXPECT_TRUE(std::signbit(got.y[1]));
  EXPECT_EQ(got.radius, s.radius);
  EXPECT_EQ(out->envelope.state().compute_s(), 1.5);  // the sender's timing passes through

  // The relay checks the values as it copies them: a NaN velocity or a zero radius anywhere
  // in the frame, and it says so and sends nothing (the coupler then names the value).
  for (int field = 0; field < 2; ++field) {
    v1::Envelope bad = e;
    if (field == 0) bad.mutable_state()->set_vx(1, std::nan(""));
    else bad.mutable_state()->set_radius(2, 0.0);
    solid.send(bad);
    auto relayed = receiveWithin(hub);
    ASSERT_TRUE(relayed && relayed->bulk);
    v1::Envelope none;
    EXPECT_FALSE(hub.forward(*relayed, none, "fluid"));
    EXPECT_FALSE(fluid.receive(std::chrono::milliseconds(50)));
  }
}

// Channel::forward passes the frame itself on when it can stamp its sequence in place (our
// encoder pads it to kSequenceBytes; a body change or a varint too short for the relay's
// sequence takes the copy with a tail instead). The receiver must read the same message
// either way, with the relay's sequence.
TEST(Channel, ForwardInPlaceRestampsTheSequence) {
  Relay relay("sphdem_channel_inplace");
  Channel &hub = relay.hub, &solid = relay.solid, &fluid = relay.fluid;

  InterfaceState s;
  s.ids = {4, 8, 15, 16, 23, 42};
  s.x = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  s.y = {1, 2, 3, 4, 5, 6};
  s.vx = {0, -0.0, 1e-300, 2, 3, 4};
  s.vy = {-1, -2, -3, -4, -5, -6};
  s.radius = {1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3};
  BulkScalars sc;
  sc.window = 3;
  sc.time = 0.75;
  sc.computeSeconds = 0.5;
  auto expectDelivered = [&](std::uint64_t sequence) {
    auto got = receiveWithin(fluid);
    ASSERT_TRUE(got && got->bulk);
    EXPECT_EQ(got->envelope.sequence(), sequence);
    const InterfaceState r = got->toState();
    EXPECT_EQ(r.window, 3u);
    EXPECT_EQ(r.time, 0.75);
    EXPECT_EQ(r.ids, s.ids);
    EXPECT_EQ(r.x, s.x);
    EXPECT_EQ(r.vx, s.vx);
    EXPECT_TRUE(std::signbit(r.vx[1]));
    EXPECT_EQ(r.radius, s.radius);
    EXPECT_FALSE(r.finalWindow);
    EXPECT_EQ(got->envelope.state().compute_s(), 0.5);
  };

  // Our encoding: the frame itself, restamped.
  ASSERT_TRUE(solid.sendState(sc, view(s)));
  auto in = receiveWithin(hub);
  ASSERT_TRUE(in && in->bulk);
  EXPECT_EQ(in->bulk->sequenceBytes, kSequenceBytes);
  v1::Envelope none;
  EXPECT_TRUE(hub.forward(*in, none, "fluid"));
  EXPECT_TRUE(in->forwardedInPlace);
  EXPECT_THROW((void)in->stateView(), std::logic_error);  // its arrays went with the frame
  expectDelivered(1);

  // A body change: the copy with a tail, as before.
  ASSERT_TRUE(solid.sendState(sc, view(s)));
  in = receiveWithin(hub);
  ASSERT_TRUE(in);
  v1::Envelope last;
  last.mutable_state()->set_final_window(true);
  EXPECT_TRUE(hub.forward(*in, last, "fluid"));
  EXPECT_FALSE(in->forwardedInPlace);
  auto got = receiveWithin(fluid);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->envelope.sequence(), 2u);
  EXPECT_TRUE(got->toState().finalWindow);

  // protobuf's own encoding (a one-byte sequence) once the relay's sequence needs two bytes:
  // the copy with a tail. 130 heartbeats take the hub's count to the fluid past 127.
  for (int k = 0; k < 130; ++k) {
    v1::Envelope hb;
    hb.mutable_heartbeat()->set_time(k);
    hub.send(hb, "fluid");
    ASSERT_TRUE(receiveWithin(fluid));
  }
  v1::Envelope plain;
  toMessage(s, *plain.mutable_state());
  plain.mutable_state()->set_window(3);
  plain.mutable_state()->set_time(0.75);
  plain.mutable_state()->set_compute_s(0.5);
  solid.send(plain);
  in = receiveWithin(hub);
  ASSERT_TRUE(in && in->bulk);
  EXPECT_EQ(in->bulk->sequenceBytes, 1u);
  EXPECT_TRUE(hub.forward(*in, none, "fluid"));
  EXPECT_FALSE(in->forwardedInPlace);
  expectDelivered(133);
}
