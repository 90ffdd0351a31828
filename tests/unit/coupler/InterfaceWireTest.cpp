// InterfaceWire: the bulk messages read and written in place must be protobuf's wire format
// exactly. The encoder must write the bytes protobuf writes; the reader, whenever it accepts
// bytes, must say what protobuf's parse of them says, and must hand anything unusual back
// (false) rather than guess.
#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <zmq.hpp>

#include "Channel.hpp"
#include "InterfaceWire.hpp"
#include "Messages.hpp"
#include "Protocol.hpp"
#include "tests/support/TempDir.hpp"

using namespace sphdem::coupling;
using google::protobuf::io::CodedOutputStream;
using google::protobuf::io::StringOutputStream;

namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

InterfaceState sampleState(std::size_t n) {
  InterfaceState s;
  s.window = 123456789;
  s.time = 0.375;
  s.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    // Ids of every varint length: small, large, negative (10 bytes on the wire).
    s.ids[k] = k % 3 == 0 ? static_cast<std::int64_t>(k) : k % 3 == 1 ? (std::int64_t{1} << 40) + k
                                                                        : -static_cast<std::int64_t>(k) - 1;
    s.x[k] = 0.5 + 1e-3 * static_cast<double>(k);
    s.y[k] = k == 1 ? -0.0 : 1e-300 * static_cast<double>(k);
    s.vx[k] = std::sin(static_cast<double>(k));
    s.vy[k] = -std::cos(static_cast<double>(k));
    s.radius[k] = 1e-3;
  }
  return s;
}

v1::Envelope envelopeOf(const InterfaceState& s, std::uint64_t sequence, double compute,
                        double wait) {
  v1::Envelope e;
  e.set_protocol_version(kProtocolVersion);
  e.set_sequence(sequence);
  toMessage(s, *e.mutable_state());
  e.mutable_state()->set_compute_s(compute);
  e.mutable_state()->set_wait_s(wait);
  return e;
}

/// The encoder's bytes with its padded sequence varint (kSequenceBytes, for a relay to restamp
/// in place) written as protobuf writes it, shortest: then they must be protobuf's bytes.
std::string unpadSequence(const std::string& bytes) {
  BulkMessage b;
  if (!readBulk(bytes.data(), bytes.size(), b) || b.sequenceBytes == 0) return bytes;
  std::string shortest;
  StringOutputStream out(&shortest);
  CodedOutputStream(&out).WriteVarint64(b.sequence);
  shortest.resize(CodedOutputStream::VarintSize64(b.sequence));
  return bytes.substr(0, b.sequenceAt) + shortest + bytes.substr(b.sequenceAt + b.sequenceBytes);
}

std::string encode(const InterfaceState& s, std::uint64_t sequence, double compute, double wait) {
  BulkScalars sc;
  sc.window = s.window;
  sc.time = s.time;
  sc.finalWindow = s.finalWindow;
  sc.computeSeconds = compute;
  sc.waitSeconds = wait;
  sc.iteration = s.iteration;
  sc.windowEnd = s.windowEnd;
  BulkEncoder enc(kProtocolVersion, sequence, sc, view(s));
  std::string out(enc.size(), '\0');
  enc.write(out.data());
  return out;
}

/// readBulk's answer must be protobuf's: same version, sequence, body, scalars and arrays.
void expectSameAsProtobuf(const std::string& bytes, const BulkMessage& b) {
  v1::Envelope e;
  ASSERT_TRUE(e.ParseFromString(bytes)) << "readBulk accepted bytes protobuf refuses";
  EXPECT_EQ(b.protocolVersion, e.protocol_version());
  EXPECT_EQ(b.sequence, e.sequence());
  ASSERT_EQ(b.body, static_cast<int>(e.body_case()));
  auto same = [](const DoubleArray& a, const auto& r) {
    if (a.size() != static_cast<std::size_t>(r.size())) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (bits(a[k]) != bits(r.Get(static_cast<int>(k)))) return false;
    return true;
  };
  auto sameIds = [](std::span<const std::int64_t> a, const auto& r) {
    return std::equal(a.begin(), a.end(), r.begin(), r.end());
  };
  if (e.has_state()) {
    const auto& m = e.state();
    EXPECT_EQ(b.scalars.window, m.window());
    EXPECT_EQ(bits(b.scalars.time), bits(m.time()));
    EXPECT_EQ(b.scalars.finalWindow, m.final_window());
    EXPECT_EQ(bits(b.scalars.computeSeconds), bits(m.compute_s()));
    EXPECT_EQ(bits(b.scalars.waitSeconds), bits(m.wait_s()));
    EXPECT_EQ(b.scalars.iteration, m.iteration());
    EXPECT_EQ(b.scalars.windowEnd, m.window_end());
    EXPECT_TRUE(sameIds(b.ids, m.ids()));
    EXPECT_TRUE(same(b.arrays[0], m.x()));
    EXPECT_TRUE(same(b.arrays[1], m.y()));
    EXPECT_TRUE(same(b.arrays[2], m.vx()));
    EXPECT_TRUE(same(b.arrays[3], m.vy()));
    EXPECT_TRUE(same(b.arrays[4], m.radius()));
  } else {
    const auto& m = e.forces();
    EXPECT_EQ(b.scalars.window, m.window());
    EXPECT_EQ(bits(b.scalars.time), bits(m.time()));
    EXPECT_EQ(b.scalars.finalWindow, m.final_window());
    EXPECT_EQ(bits(b.scalars.reactionX), bits(m.reaction_x()));
    EXPECT_EQ(bits(b.scalars.reactionY), bits(m.reaction_y()));
    EXPECT_EQ(bits(b.scalars.computeSeconds), bits(m.compute_s()));
    EXPECT_EQ(bits(b.scalars.waitSeconds), bits(m.wait_s()));
    EXPECT_EQ(b.scalars.iteration, m.iteration());
    EXPECT_TRUE(sameIds(b.ids, m.ids()));
    EXPECT_TRUE(same(b.arrays[0], m.fx()));
    EXPECT_TRUE(same(b.arrays[1], m.fy()));
  }
}

/// Bytes written field by field, for encodings protobuf's serializer never produces.
struct Writer {
  std::string bytes;
  void tag(int field, int wire) { varint((static_cast<std::uint64_t>(field) << 3) | wire); }
  void varint(std::uint64_t v) {
    StringOutputStream s(&bytes);
    CodedOutputStream(&s).WriteVarint64(v);
  }
  void fixed(double v) {
    StringOutputStream s(&bytes);
    CodedOutputStream(&s).WriteLittleEndian64(bits(v));
  }
  void nested(int field, const std::string& body) {
    tag(field, 2);
    varint(body.size());
    bytes += body;
  }
};

}  // namespace

TEST(InterfaceWire, EncoderWritesProtobufsBytes) {
  for (std::size_t n : {0, 1, 3, 1000}) {
    InterfaceState s = sampleState(n);
    const std::string bytes = encode(s, 42, 1.25e-3, 0.5);
    EXPECT_EQ(unpadSequence(bytes), envelopeOf(s, 42, 1.25e-3, 0.5).SerializeAsString())
        << n << " particles";
    BulkMessage b;
    ASSERT_TRUE(readBulk(bytes.data(), bytes.size(), b));
    EXPECT_EQ(b.sequence, 42u);
    EXPECT_EQ(b.sequenceBytes, kSequenceBytes);
    expectSameAsProtobuf(bytes, b);
    // Defaults that proto3 leaves out, and the ones it keeps (-0.0, true).
    s.window = 0;
    s.time = -0.0;
    s.finalWindow = true;
    EXPECT_EQ(unpadSequence(encode(s, 1, 0.0, -0.0)),
              envelopeOf(s, 1, 0.0, -0.0).SerializeAsString());
    // An implicit scheme's fields: the iteration (a varint of one and of two bytes) and the
    // window-end flag, after wait_s in field order as protobuf writes them.
    for (std::uint32_t iteration : {3u, 300u}) {
      s.iteration = iteration;
      s.windowEnd = true;
      const std::string implicitBytes = encode(s, 5, 0.25, 0.5);
      EXPECT_EQ(unpadSequence(implicitBytes), envelopeOf(s, 5, 0.25, 0.5).SerializeAsString());
      BulkMessage read;
      ASSERT_TRUE(readBulk(implicitBytes.data(), implicitBytes.size(), read));
      EXPECT_EQ(read.scalars.iteration, iteration);
      EXPECT_TRUE(read.scalars.windowEnd);
      expectSameAsProtobuf(implicitBytes, read);
    }
  }
  InterfaceForces f;
  f.ids = {3, -7, 1LL << 50};
  f.fx = {1.5, -0.0, 1e300};
  f.fy = {0, 2, 3};
  f.reactionX = -1.5;
  f.reactionY = 0.0;
  BulkScalars sc;
  sc.window = 9;
  sc.time = 0.125;
  sc.reactionX = f.reactionX;
  sc.reactionY = f.reactionY;
  sc.computeSeconds = 2.0;
  BulkEncoder enc(kProtocolVersion, 77, sc, view(f));
  std::string got(enc.size(), '\0');
  enc.write(got.data());
  v1::Envelope e;
  e.set_protocol_version(kProtocolVersion);
  e.set_sequence(77);
  f.window = 9;
  f.time = 0.125;
  toMessage(f, *e.mutable_forces());
  e.mutable_forces()->set_compute_s(2.0);
  EXPECT_EQ(unpadSequence(got), e.SerializeAsString());
  sc.iteration = 7;
  BulkEncoder iterated(kProtocolVersion, 78, sc, view(f));
  std::string gotIterated(iterated.size(), '\0');
  iterated.write(gotIterated.data());
  e.set_sequence(78);
  e.mutable_forces()->set_iteration(7);
  EXPECT_EQ(unpadSequence(gotIterated), e.SerializeAsString());
  BulkMessage readIterated;
  ASSERT_TRUE(readBulk(gotIterated.data(), gotIterated.size(), readIterated));
  EXPECT_EQ(readIterated.scalars.iteration, 7u);
  // The padded sequence: any value below 2^35 in kSequenceBytes bytes, a larger one as long as
  // it needs; protobuf reads each as the value.
  for (std::uint64_t sequence : {std::uint64_t{1}, std::uint64_t{127}, std::uint64_t{128},
                                 (std::uint64_t{1} << 35) - 1, std::uint64_t{1} << 35,
                                 ~std::uint64_t{0}}) {
    InterfaceState one = sampleState(2);
    const std::string bytes = encode(one, sequence, 0.0, 0.0);
    v1::Envelope parsed;
    ASSERT_TRUE(parsed.ParseFromString(bytes));
    EXPECT_EQ(parsed.sequence(), sequence);
    BulkMessage b;
    ASSERT_TRUE(readBulk(bytes.data(), bytes.size(), b));
    EXPECT_EQ(b.sequenceBytes,
              std::max<std::size_t>(kSequenceBytes, CodedOutputStream::VarintSize64(sequence)));
  }
  std::uint8_t v[10];
  EXPECT_FALSE(writePaddedVarint(v, 2, 1u << 14));  // needs 3 bytes
  EXPECT_TRUE(writePaddedVarint(v, 3, 1u << 14));
  EXPECT_FALSE(writePaddedVarint(v, 0, 0));
  EXPECT_FALSE(writePaddedVarint(v, 11, 0));
}

TEST(InterfaceWire, ReaderSaysWhatProtobufSays) {
  const InterfaceState s = sampleState(257);
  const std::string bytes = envelopeOf(s, 5, 1e-3, 2e-3).SerializeAsString();
  BulkMessage b;
  ASSERT_TRUE(readBulk(bytes.data(), bytes.size(), b));
  expectSameAsProtobuf(bytes, b);
  // A relay's appended tail (what Channel::forward sends): later scalars win, bodies merge.
  v1::Envelope tail;
  tail.set_protocol_version(kProtocolVersion);
  tail.set_sequence(3);
  tail.mutable_state()->set_final_window(true);
  const std::string forwarded = bytes + tail.SerializeAsString();
  ASSERT_TRUE(readBulk(forwarded.data(), forwarded.size(), b));
  expectSameAsProtobuf(forwarded, b);
  EXPECT_EQ(b.sequence, 3u);
  EXPECT_TRUE(b.scalars.finalWindow);
  EXPECT_TRUE(std::equal(b.ids.begin(), b.ids.end(), s.ids.begin(), s.ids.end()));
}

TEST(InterfaceWire, IdsMemoGivesTheSameBytesAndIds) {
  // A Channel keeps the last ids it sent and received (IdsMemo); whatever the memo holds, the
  // bytes written and the ids read must be those without it.
  InterfaceState s = sampleState(300);
  BulkScalars sc;
  sc.window = 4;
  sc.time = 0.5;
  auto encode = [&](IdsMemo* memo) {
    BulkEncoder enc(kProtocolVersion, 11, sc, view(s), memo);
    std::string out(enc.size(), '\0');
    enc.write(out.data());
    return out;
  };
  IdsMemo sent;
  const std::string plain = encode(nullptr);
  EXPECT_EQ(encode(&sent), plain);  // empty memo: encoded into it
  ASSERT_TRUE(sent.ids);
  EXPECT_EQ(*sent.ids, s.ids);
  EXPECT_EQ(encode(&sent), plain);  // the same ids: its bytes
  IdsMemo received;
  BulkMessage first, again;
  ASSERT_TRUE(readBulk(plain.data(), plain.size(), first, &received));
  ASSERT_TRUE(readBulk(plain.data(), plain.size(), again, &received));
  EXPECT_EQ(again.idsStorage, received.ids);  // the second read took the memo's ids
  EXPECT_TRUE(std::equal(again.ids.begin(), again.ids.end(), s.ids.begin(), s.ids.end()));
  expectSameAsProtobuf(plain, again);
  // Forces with the same ids share the state's list (so the coupler's check that they are the
  // state's ids is a pointer comparison).
  InterfaceForces f;
  f.ids = s.ids;
  f.fx.assign(s.ids.size(), 1.0);
  f.fy.assign(s.ids.size(), -1.0);
  BulkEncoder fenc(kProtocolVersion, 12, sc, view(f));
  std::string forcesBytes(fenc.size(), '\0');
  ASSERT_TRUE(fenc.write(forcesBytes.data()));
  BulkMessage forces;
  ASSERT_TRUE(readBulk(forcesBytes.data(), forcesBytes.size(), forces, &received));
  EXPECT_EQ(forces.idsStorage, again.idsStorage);
  expectSameAsProtobuf(forcesBytes, forces);
  // Other ids (one changed, one fewer), with the memo holding the old ones: read and written
  // as they are, and remembered in their place.
  s.ids[150] += 1;
  s.ids.pop_back();
  s.x.pop_back();
  s.y.pop_back();
  s.vx.pop_back();
  s.vy.pop_back();
  s.radius.pop_back();
  const std::string changed = encode(nullptr);
  EXPECT_EQ(encode(&sent), changed);
  EXPECT_EQ(*sent.ids, s.ids);
  BulkMessage third;
  ASSERT_TRUE(readBulk(changed.data(), changed.size(), third, &received));
  expectSameAsProtobuf(changed, third);
  EXPECT_EQ(third.idsStorage, received.ids);
  EXPECT_TRUE(std::equal(third.ids.begin(), third.ids.end(), s.ids.begin(), s.ids.end()));
  // The message read before still holds its own ids.
  EXPECT_EQ(again.ids.size(), 300u);
}

TEST(InterfaceWire, ReaderLeavesWhatItDoesNotKnowToProtobuf) {
  BulkMessage b;
  auto refused = [&](const std::string& bytes) { return !readBulk(bytes.data(), bytes.size(), b); };
  // Another body.
  v1::Envelope hb;
  hb.mutable_heartbeat()->set_time(1.0);
  EXPECT_TRUE(refused(hb.SerializeAsString()));
  // An unpacked array (proto3 parsers must accept it; protobuf does, readBulk hands it back).
  Writer unpacked;
  {
    Writer body;
    body.tag(4, 1);
    body.fixed(0.5);
    unpacked.nested(12, body.bytes);
  }
  EXPECT_TRUE(refused(unpacked.bytes));
  v1::Envelope parsed;
  ASSERT_TRUE(parsed.ParseFromString(unpacked.bytes));
  EXPECT_EQ(parsed.state().x_size(), 1);
  // An unknown field inside the body, and at the top.
  Writer unknownInside, unknownTop;
  {
    Writer body;
    body.tag(20, 0);
    body.varint(1);
    unknownInside.nested(12, body.bytes);
    unknownTop.tag(99, 0);
    unknownTop.varint(1);
    unknownTop.nested(12, "");
  }
  EXPECT_TRUE(refused(unknownInside.bytes));
  EXPECT_TRUE(refused(unknownTop.bytes));
  // An array in two parts (protobuf concatenates them), and both bodies (the last one wins).
  const std::string one = envelopeOf(sampleState(2), 1, 0, 0).SerializeAsString();
  EXPECT_TRUE(refused(one + one));
  v1::Envelope forces;
  forces.mutable_forces()->set_window(1);
  EXPECT_TRUE(refused(one + forces.SerializeAsString()));
  // Packed doubles whose length is not a multiple of 8 (protobuf refuses them too).
  Writer ragged;
  {
    Writer body;
    body.tag(4, 2);
    body.varint(5);
    body.bytes += std::string(5, '\1');
    ragged.nested(12, body.bytes);
  }
  EXPECT_TRUE(refused(ragged.bytes));
  EXPECT_TRUE(refused(""));  // an empty Envelope has no body
  // A tag cut off by the end of its body (the fuzzer's first finding: the cut-off read
  // consumed the byte, and the body then looked complete).
  EXPECT_TRUE(refused(std::string("\x62\x01\xf1", 3)));
  // A length prefix of 6 bytes (zero, over-long): protobuf takes at most 5.
  const std::string overlong("\x62\x80\x80\x80\x80\x80\x00", 7);
  EXPECT_FALSE(v1::Envelope().ParseFromString(overlong));
  EXPECT_TRUE(refused(overlong));
}

TEST(InterfaceWire, AnyBytesItAcceptsProtobufReadsAlike) {
  // Every prefix of a message (most cut a field), then random byte changes: whenever readBulk
  // accepts, protobuf must parse the same bytes to the same message.
  const std::string good = envelopeOf(sampleState(9), 11, 0.5, 0.25).SerializeAsString() +
                           [] {
                             v1::Envelope t;
                             t.set_sequence(12);
                             t.mutable_state()->set_final_window(true);
                             return t.SerializeAsString();
                           }();
  BulkMessage b;
  int accepted = 0;
  for (std::size_t n = 0; n <= good.size(); ++n) {
    const std::string prefix = good.substr(0, n);
    if (readBulk(prefix.data(), prefix.size(), b)) {
      ++accepted;
      expectSameAsProtobuf(prefix, b);
    }
  }
  EXPECT_GE(accepted, 2);  // at least the whole message and the message without its tail
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 20000; ++trial) {
    std::string bytes = good;
    const int changes = 1 + static_cast<int>(rng() % 3);
    for (int c = 0; c < changes; ++c) bytes[rng() % bytes.size()] = static_cast<char>(rng() & 0xff);
    if (readBulk(bytes.data(), bytes.size(), b)) expectSameAsProtobuf(bytes, b);
    if (testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trial;
      break;
    }
  }
}

TEST(InterfaceWire, ChannelFallsBackToProtobufForOtherEncodings) {
  // A third-party sender that writes its arrays unpacked: the channel must still deliver them.
  const sphdem::testutil::TempDir dir("sphdem_wire");  // removed after the sockets close
  const std::string endpoint = "ipc://" + dir.file("w.sock");
  Channel hub(Channel::Kind::Router, endpoint);
  zmq::context_t ctx(1);
  zmq::socket_t peer(ctx, zmq::socket_type::dealer);
  peer.set(zmq::sockopt::routing_id, "solid");
  peer.connect(endpoint);
  Writer w;
  w.tag(1, 0);
  w.varint(kProtocolVersion);
  w.tag(2, 0);
  w.varint(1);
  {
    Writer body;
    body.tag(3, 0);  // ids unpacked
    body.varint(4);
    body.tag(3, 0);
    body.varint(8);
    for (int field = 4; field <= 8; ++field)
      for (double v : {0.5, 1.5}) {
        body.tag(field, 1);
        body.fixed(v + field);
      }
    w.nested(12, body.bytes);
  }
  peer.send(zmq::buffer(w.bytes));
  auto in = hub.receive(std::chrono::milliseconds(3000));
  ASSERT_TRUE(in);
  EXPECT_FALSE(in->bulk);
  const InterfaceState s = in->toState();
  EXPECT_EQ(s.ids, (std::vector<std::int64_t>{4, 8}));
  EXPECT_EQ(s.x, (std::vector<double>{4.5, 5.5}));
  EXPECT_EQ(s.radius, (std::vector<double>{8.5, 9.5}));
  peer.close();
}
