#include "InterfaceWire.hpp"

#include <google/protobuf/io/coded_stream.h>

#include <algorithm>
#include <bit>
#include <climits>
#include <cstring>
#include <memory>

#include "coupling.pb.h"

namespace sphdem::coupling {
namespace {

using google::protobuf::io::CodedInputStream;
using google::protobuf::io::CodedOutputStream;
using Env = v1::Envelope;
using State = v1::InterfaceState;
using Forces = v1::InterfaceForces;

// Protobuf wire types (the low three bits of a tag).
constexpr std::uint32_t kVarint = 0, kFixed64 = 1, kLengthDelimited = 2;

// Field numbers as plain ints (the generated constants are of a different enum per message).
constexpr int kStateFinal = State::kFinalWindowFieldNumber;
constexpr int kForcesFinal = Forces::kFinalWindowFieldNumber;
constexpr int kWindow = State::kWindowFieldNumber, kTime = State::kTimeFieldNumber;
constexpr int kIds = State::kIdsFieldNumber;
constexpr int kCompute = State::kComputeSFieldNumber, kWait = State::kWaitSFieldNumber;
constexpr int kIteration = State::kIterationFieldNumber;
constexpr int kWindowEnd = State::kWindowEndFieldNumber;
static_assert(kWindow == static_cast<int>(Forces::kWindowFieldNumber) &&
              kTime == static_cast<int>(Forces::kTimeFieldNumber) &&
              kIds == static_cast<int>(Forces::kIdsFieldNumber) &&
              kCompute == static_cast<int>(Forces::kComputeSFieldNumber) &&
              kWait == static_cast<int>(Forces::kWaitSFieldNumber) &&
              kIteration == static_cast<int>(Forces::kIterationFieldNumber),
              "both bodies number these fields alike, and are read and written alike");

constexpr std::uint32_t tag(int field, std::uint32_t wireType) {
  return (static_cast<std::uint32_t>(field) << 3) | wireType;
}

/// One varint byte by byte, at most 10 bytes: false if its 10th byte holds more than bit 63
/// (left to protobuf to judge). The caller knows a byte < 0x80 ends it before the field's end.
bool readLongVarint(const std::uint8_t*& p, std::uint64_t& value) {
  value = 0;
  for (int shift = 0;; shift += 7) {
    const std::uint8_t b = *p++;
    if (shift == 63 && b > 1) return false;
    value |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if (b < 0x80) return true;
    if (shift == 63) return false;
  }
}

/// Decodes the packed varints in [p, end) as int64 ids. The count is the number of bytes
/// without the continuation bit (one vectorised pass), so the ids are written in place. The
/// one- to three-byte ids of a solid's surface (up to 2 million particles) take an unrolled
/// path whose branches, the same for every id of one length, predict well; perf, 10 k-particle
/// exchange: the library's out-of-line varint call per id, then a byte loop, were the largest
/// cost of reading a message. False on a varint cut off by `end` or invalid (see above).
bool readPackedIds(const std::uint8_t* p, const std::uint8_t* end, std::vector<std::int64_t>& ids) {
  std::size_t count = 0;
  for (const std::uint8_t* q = p; q < end; ++q) count += *q < 0x80;
  if (p < end && end[-1] >= 0x80) return false;  // the last varint is cut off
  ids.resize(count);
  // Reads past p[0] are in range: a byte >= 0x80 is never the last one (checked above).
  for (std::size_t k = 0; k < count; ++k) {
    std::uint64_t v = p[0];
    if (v < 0x80) {
      p += 1;
    } else if (p[1] < 0x80) {
      v = (v & 0x7f) | static_cast<std::uint64_t>(p[1]) << 7;
      p += 2;
    } else if (p[2] < 0x80) {
      v = (v & 0x7f) | static_cast<std::uint64_t>(p[1] & 0x7f) << 7 |
          static_cast<std::uint64_t>(p[2]) << 14;
      p += 3;
    } else if (!readLongVarint(p, v)) {
      return false;
    }
    ids[k] = static_cast<std::int64_t>(v);
  }
  return true;
}

/// A length prefix as protobuf reads one: at most 5 bytes, less than 2 GiB, and within the
/// bytes left (CodedInputStream::ReadVarint32 would take 10 bytes and drop the high bits).
bool readLength(CodedInputStream& in, std::uint32_t& length) {
  const int start = in.CurrentPosition();
  std::uint64_t v = 0;
  if (!in.ReadVarint64(&v) || in.CurrentPosition() - start > 5 || v > INT_MAX) return false;
  length = static_cast<std::uint32_t>(v);
  return length <= static_cast<std::uint32_t>(in.BytesUntilLimit());
}

double asDouble(std::uint64_t bits) { return std::bit_cast<double>(bits); }

/// Where in `out` a body's double field goes (state: x..radius = 0..4; forces: fx, fy = 0, 1),
/// or -1 if `field` is not one of that body's double arrays.
int arraySlot(int body, int field) {
  if (body == Env::kState && field >= State::kXFieldNumber && field <= State::kRadiusFieldNumber)
    return field - State::kXFieldNumber;
  if (body == Env::kForces && field >= Forces::kFxFieldNumber && field <= Forces::kFyFieldNumber)
    return field - Forces::kFxFieldNumber;
  return -1;
}

/// The packed ids in [p, p + length) into `out`: the memo's when the bytes are its bytes,
/// else decoded (and then remembered by the memo). False on invalid varints.
bool readIds(const std::uint8_t* p, std::size_t length, BulkMessage& out, IdsMemo* memo) {
  if (memo && memo->ids && memo->bytes.size() == length &&
      (length == 0 || std::memcmp(memo->bytes.data(), p, length) == 0)) {
    out.idsStorage = memo->ids;
  } else {
    auto ids = std::make_shared<std::vector<std::int64_t>>();
    if (!readPackedIds(p, p + length, *ids)) return false;
    if (memo) {
      memo->bytes.assign(p, p + length);
      memo->ids = ids;
    }
    out.idsStorage = std::move(ids);
  }
  out.ids = *out.idsStorage;
  return true;
}

/// Reads one InterfaceState/InterfaceForces body (the stream limited to it) into `out`,
/// merging with what an earlier part of the same body set. `seen` marks arrays already read.
bool readBody(CodedInputStream& in, const std::uint8_t* base, int body, BulkMessage& out,
              unsigned& seen, IdsMemo* memo) {
  const bool state = body == Env::kState;
  for (;;) {
    if (in.BytesUntilLimit() == 0) return true;  // the body's end
    // Decided before reading: a tag cut off by the limit may still consume its bytes.
    const std::uint32_t t = in.ReadTag();
    if (t == 0) return false;  // an invalid tag 0, or a tag cut off
    const int field = static_cast<int>(t >> 3);
    const std::uint32_t wire = t & 7;
    std::uint64_t u = 0;
    if (wire == kLengthDelimited) {
      std::uint32_t length = 0;
      if (!readLength(in, length)) return false;
      const std::uint8_t* p = base + in.CurrentPosition();
      const int slot = arraySlot(body, field);
      // Both bodies number their ids 3; a field read twice would be concatenated by protobuf.
      const unsigned bit = 1u << (slot < 0 ? 5 : slot);
      if (field == kIds && slot < 0) {
        if ((seen & bit) || !readIds(p, length, out, memo)) return false;
      } else if (slot >= 0) {
        if ((seen & bit) || length % 8 != 0) return false;
        out.arrays[slot] = DoubleArray::atBytes(p, length / 8);
      } else {
        return false;  // an unknown field
      }
      seen |= bit;
      if (!in.Skip(static_cast<int>(length))) return false;
    } else if (wire == kVarint) {
      if (!in.ReadVarint64(&u)) return false;
      if (field == kWindow) out.scalars.window = u;
      else if (field == (state ? kStateFinal : kForcesFinal))
        out.scalars.finalWindow = u != 0;
      else if (field == kIteration) out.scalars.iteration = static_cast<std::uint32_t>(u);
      else if (state && field == kWindowEnd) out.scalars.windowEnd = u != 0;
      else return false;
    } else if (wire == kFixed64) {
      if (!in.ReadLittleEndian64(&u)) return false;
      const double v = asDouble(u);
      if (field == kTime) out.scalars.time = v;
      else if (field == kCompute) out.scalars.computeSeconds = v;
      else if (field == kWait) out.scalars.waitSeconds = v;
      else if (!state && field == Forces::kReactionXFieldNumber) out.scalars.reactionX = v;
      else if (!state && field == Forces::kReactionYFieldNumber) out.scalars.reactionY = v;
      else return false;
    } else {
      return false;  // unpacked arrays, groups, 32-bit fields: not ours
    }
  }
}

std::uint64_t bitsOf(double v) { return std::bit_cast<std::uint64_t>(v); }

/// The bytes BulkEncoder gives a sequence: kSequenceBytes, or more for one of 2^35 or above.
std::size_t sequenceWidth(std::uint64_t sequence) {
  return std::max<std::size_t>(kSequenceBytes, CodedOutputStream::VarintSize64(sequence));
}

}  // namespace

bool writePaddedVarint(std::uint8_t* at, std::size_t width, std::uint64_t sequence) {
  if (width == 0 || width > 10 || CodedOutputStream::VarintSize64(sequence) > width) return false;
  for (std::size_t k = 0; k + 1 < width; ++k) {
    at[k] = static_cast<std::uint8_t>((sequence & 0x7f) | 0x80);
    sequence >>= 7;
  }
  at[width - 1] = static_cast<std::uint8_t>(sequence);  // < 0x80: it fits (checked above)
  return true;
}

InterfaceStateView BulkMessage::stateView() const {
  return {scalars.time, ids, arrays[0], arrays[1], arrays[2], arrays[3], arrays[4]};
}

InterfaceForcesView BulkMessage::forcesView() const {
  return {scalars.window, scalars.time,      ids, arrays[0], arrays[1],
          scalars.reactionX, scalars.reactionY};
}

bool readBulk(const void* data, std::size_t size, BulkMessage& out, IdsMemo* memo) {
  if (size > static_cast<std::size_t>(INT_MAX)) return false;
  const auto* base = static_cast<const std::uint8_t*>(data);
  CodedInputStream in(base, static_cast<int>(size));
  (void)in.PushLimit(static_cast<int>(size));
  out = BulkMessage{};
  unsigned seen = 0;
  int sequences = 0;
  for (;;) {
    if (in.BytesUntilLimit() == 0) return out.body != 0;  // the end; an Envelope needs a body here
    const std::uint32_t t = in.ReadTag();
    if (t == 0) return false;
    const int field = static_cast<int>(t >> 3);
    if (t == tag(Env::kProtocolVersionFieldNumber, kVarint)) {
      if (!in.ReadVarint32(&out.protocolVersion)) return false;
    } else if (t == tag(Env::kSequenceFieldNumber, kVarint)) {
      const auto at = static_cast<std::size_t>(in.CurrentPosition());
      if (!in.ReadVarint64(&out.sequence)) return false;
      // A second one (a relay's tail) replaces the first: then neither is "the" place.
      const bool first = ++sequences == 1;
      out.sequenceAt = first ? at : 0;
      out.sequenceBytes = first ? static_cast<std::size_t>(in.CurrentPosition()) - at : 0;
    } else if ((field == Env::kStateFieldNumber || field == Env::kForcesFieldNumber) &&
               (t & 7) == kLengthDelimited) {
      const int body = field == Env::kStateFieldNumber ? Env::kState : Env::kForces;
      if (out.body != 0 && out.body != body) return false;  // the oneof switched: rare, not ours
      out.body = body;
      std::uint32_t length = 0;
      if (!readLength(in, length)) return false;
      const auto limit = in.PushLimit(static_cast<int>(length));
      if (!readBody(in, base, body, out, seen, memo)) return false;
      in.PopLimit(limit);
    } else {
      return false;  // another body or an unknown field: the generated parser's job
    }
  }
}

BulkEncoder::BulkEncoder(std::uint32_t version, std::uint64_t sequence, const BulkScalars& scalars,
                         const InterfaceStateView& state, IdsMemo* memo)
    : version_(version), sequence_(sequence), scalars_(scalars), body_(Env::kState),
      ids_(state.ids), arrays_{state.x, state.y, state.vx, state.vy, state.radius},
      arrayCount_(5) {
  measure(memo);
}

BulkEncoder::BulkEncoder(std::uint32_t version, std::uint64_t sequence, const BulkScalars& scalars,
                         const InterfaceForcesView& forces, IdsMemo* memo)
    : version_(version), sequence_(sequence), scalars_(scalars), body_(Env::kForces),
      ids_(forces.ids), arrays_{forces.fx, forces.fy}, arrayCount_(2) {
  measure(memo);
}

// Sizes as protobuf counts them: proto3 leaves out a zero scalar (a double whose bits are all
// zero; -0.0 is written), false and an empty array; every tag here is one byte (fields < 16).
void BulkEncoder::measure(IdsMemo* memo) {
  if (memo && !(memo->ids && std::equal(ids_.begin(), ids_.end(), memo->ids->begin(),
                                        memo->ids->end()))) {
    // New ids: encoded once, into the memo (at most 10 bytes each), and copied from there.
    memo->bytes.resize(10 * ids_.size());
    std::uint8_t* q = memo->bytes.data();
    for (std::int64_t id : ids_)
      q = CodedOutputStream::WriteVarint64ToArray(static_cast<std::uint64_t>(id), q);
    memo->bytes.resize(static_cast<std::size_t>(q - memo->bytes.data()));
    memo->ids = std::make_shared<const std::vector<std::int64_t>>(ids_.begin(), ids_.end());
  }
  idsFrom_ = memo;
  idsBytes_ = 0;
  if (memo)
    idsBytes_ = memo->bytes.size();
  else
    for (std::int64_t id : ids_)
      idsBytes_ += CodedOutputStream::VarintSize64(static_cast<std::uint64_t>(id));
  auto packed = [](std::size_t bytes) {
    return bytes == 0 ? 0 : 1 + CodedOutputStream::VarintSize32(static_cast<std::uint32_t>(bytes)) + bytes;
  };
  std::size_t b = 0;
  if (scalars_.window != 0) b += 1 + CodedOutputStream::VarintSize64(scalars_.window);
  if (bitsOf(scalars_.time) != 0) b += 9;
  b += packed(idsBytes_);
  for (std::size_t k = 0; k < arrayCount_; ++k) b += packed(8 * arrays_[k].size());
  if (body_ == Env::kForces) {
    if (bitsOf(scalars_.reactionX) != 0) b += 9;
    if (bitsOf(scalars_.reactionY) != 0) b += 9;
  }
  if (scalars_.finalWindow) b += 2;
  if (bitsOf(scalars_.computeSeconds) != 0) b += 9;
  if (bitsOf(scalars_.waitSeconds) != 0) b += 9;
  if (scalars_.iteration != 0) b += 1 + CodedOutputStream::VarintSize32(scalars_.iteration);
  if (body_ == Env::kState && scalars_.windowEnd) b += 2;
  bodyBytes_ = b;
  size_ = (version_ != 0 ? 1 + CodedOutputStream::VarintSize32(version_) : 0) +
          (sequence_ != 0 ? 1 + sequenceWidth(sequence_) : 0) + 1 +
          CodedOutputStream::VarintSize32(static_cast<std::uint32_t>(bodyBytes_)) + bodyBytes_;
}

bool BulkEncoder::write(void* out) const {
  auto* p = static_cast<std::uint8_t*>(out);
  auto varint = [&](int field, std::uint64_t v) {
    p = CodedOutputStream::WriteTagToArray(tag(field, kVarint), p);
    p = CodedOutputStream::WriteVarint64ToArray(v, p);
  };
  auto fixed = [&](int field, double v) {
    if (bitsOf(v) == 0) return;
    p = CodedOutputStream::WriteTagToArray(tag(field, kFixed64), p);
    p = CodedOutputStream::WriteLittleEndian64ToArray(bitsOf(v), p);
  };
  auto head = [&](int field, std::size_t bytes) {
    p = CodedOutputStream::WriteTagToArray(tag(field, kLengthDelimited), p);
    p = CodedOutputStream::WriteVarint32ToArray(static_cast<std::uint32_t>(bytes), p);
  };
  const bool state = body_ == Env::kState;
  if (version_ != 0) varint(Env::kProtocolVersionFieldNumber, version_);
  if (sequence_ != 0) {  // padded to kSequenceBytes: a relay restamps it in place
    p = CodedOutputStream::WriteTagToArray(tag(Env::kSequenceFieldNumber, kVarint), p);
    const std::size_t width = sequenceWidth(sequence_);
    (void)writePaddedVarint(p, width, sequence_);
    p += width;
  }
  head(state ? Env::kStateFieldNumber : Env::kForcesFieldNumber, bodyBytes_);
  if (scalars_.window != 0) varint(kWindow, scalars_.window);
  fixed(kTime, scalars_.time);
  if (idsBytes_ > 0) {
    head(kIds, idsBytes_);
    if (idsFrom_) {
      std::memcpy(p, idsFrom_->bytes.data(), idsBytes_);
      p += idsBytes_;
    } else {
      for (std::int64_t id : ids_)
        p = CodedOutputStream::WriteVarint64ToArray(static_cast<std::uint64_t>(id), p);
    }
  }
  const int first = state ? static_cast<int>(State::kXFieldNumber) : static_cast<int>(Forces::kFxFieldNumber);
  bool valuesOk = true;
  for (std::size_t k = 0; k < arrayCount_; ++k) {
    const std::size_t bytes = 8 * arrays_[k].size();
    if (bytes == 0) continue;
    head(first + static_cast<int>(k), bytes);
    // The wire's doubles are the host's (LE); checked as they are copied (a radius: > 0).
    valuesOk &= copyChecked(p, arrays_[k].bytes(), arrays_[k].size(), state && k == 4);
    p += bytes;
  }
  if (!state) {
    fixed(Forces::kReactionXFieldNumber, scalars_.reactionX);
    fixed(Forces::kReactionYFieldNumber, scalars_.reactionY);
  }
  if (scalars_.finalWindow)
    varint(state ? kStateFinal : kForcesFinal, 1);
  fixed(kCompute, scalars_.computeSeconds);
  fixed(kWait, scalars_.waitSeconds);
  if (scalars_.iteration != 0) varint(kIteration, scalars_.iteration);
  if (state && scalars_.windowEnd) varint(kWindowEnd, 1);
  return valuesOk;
}

}  // namespace sphdem::coupling
