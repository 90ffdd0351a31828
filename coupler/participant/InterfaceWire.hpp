#pragma once
// The two bulk messages (an Envelope whose body is an InterfaceState or InterfaceForces) read
// and written in place, in exactly protobuf's wire format (proto/coupling.proto).
//
// Why: through the generated classes every array is copied twice on each side (struct ->
// RepeatedField -> bytes, bytes -> RepeatedField -> struct), and the coupler parses each array
// only to check it (perf, 10 k-particle exchange: copies and the generated parse/serialize were
// most of the coupled path's time over a raw round trip). Here a sender writes its arrays
// straight into the frame, and a receiver checks them in the frame and copies them out once.
//
// Every other message, and any bulk message this reader does not recognise as a plain
// encoding, goes through the generated classes: readBulk() returns false and the caller parses
// the frame with protobuf, which then decides (and names) what is wrong with it.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "InterfaceData.hpp"

namespace sphdem::coupling {

/// The scalars of an InterfaceState or InterfaceForces body (proto3 defaults: zero, false).
struct BulkScalars {
  std::uint64_t window = 0;
  double time = 0.0;
  bool finalWindow = false;
  double computeSeconds = 0.0, waitSeconds = 0.0;
  double reactionX = 0.0, reactionY = 0.0;  // InterfaceForces only
  std::uint32_t iteration = 0;              // implicit schemes: the window's iteration
  bool windowEnd = false;                   // InterfaceState only: the state at t_n+1
};

/// One list of ids both as protobuf's packed varints and decoded: the last ids a Channel sent
/// or received. A window's forces carry its state's ids, and a solid's interface keeps its
/// particles window after window, so the next message's ids are usually the same: comparing
/// the bytes (or the ids) with these replaces decoding (or measuring and encoding) them (perf,
/// 10 k-particle exchange: the four decodes per window were 7.5 % of the samples, the sender's
/// size pass 2.5 %), and two messages read with the same memo share one decoded list. Which
/// message the memo came from does not matter for what is read: a hit is equal bytes, which
/// decode to equal ids.
struct IdsMemo {
  std::vector<std::uint8_t> bytes;                       // the packed field's payload
  std::shared_ptr<const std::vector<std::int64_t>> ids;  // those bytes decoded; null: empty memo
};

/// An Envelope holding an InterfaceState or InterfaceForces, as read by readBulk().
struct BulkMessage {
  std::uint32_t protocolVersion = 0;
  std::uint64_t sequence = 0;
  int body = 0;  // v1::Envelope::kState or v1::Envelope::kForces
  BulkScalars scalars;
  /// Where the Envelope's `sequence` varint lies in the frame, and its length in bytes (0: no
  /// sequence, or more than one), so that a relay can stamp its own in place (restampSequence).
  std::size_t sequenceAt = 0, sequenceBytes = 0;
  std::span<const std::int64_t> ids;  // decoded (varints cannot be read in place), in idsStorage
  std::shared_ptr<const std::vector<std::int64_t>> idsStorage;  // shared with an IdsMemo on a hit
  // State: x, y, vx, vy, radius. Forces: fx, fy in the first two. Each points into the frame.
  DoubleArray arrays[5];

  InterfaceStateView stateView() const;
  InterfaceForcesView forcesView() const;
};

/// Reads `size` bytes as an Envelope with an InterfaceState or InterfaceForces body, fields in
/// any order and repeated as protobuf merges them (the coupler appends its own version,
/// sequence and final_window to the bytes it forwards). Returns false, leaving `out` unspecified,
/// for anything else: another body, an unknown field, an array sent unpacked or in two parts,
/// both bodies, or bytes that are not valid protobuf. On true, `out` says what protobuf's
/// parse of the same bytes says (the fuzz target fuzz_envelope checks this), its arrays
/// pointing into `data`, which must outlive it. With a `memo`, ids whose bytes are the memo's
/// are taken from it instead of decoded, and other ids, once decoded, become it.
bool readBulk(const void* data, std::size_t size, BulkMessage& out, IdsMemo* memo = nullptr);

/// The width of the `sequence` varint BulkEncoder writes: 5 bytes hold any sequence below
/// 2^35, so a relay can overwrite it with its own sequence in place instead of copying the
/// frame to append one (a varint with redundant continuation bytes is valid protobuf; every
/// parser reads the value).
inline constexpr std::size_t kSequenceBytes = 5;

/// Writes `sequence` as a varint of exactly `width` bytes at `at` (padded with continuation
/// bytes). False, writing nothing, if it needs more than `width` bytes (or width > 10).
bool writePaddedVarint(std::uint8_t* at, std::size_t width, std::uint64_t sequence);

/// The Envelope {protocol_version, sequence, state or forces} that protobuf's SerializeToArray
/// writes, byte for byte except that the sequence is a kSequenceBytes varint (parsed to the
/// same message), written from the arrays where they are: the scalars come from
/// `scalars` (the view's time and reactions are not used), the arrays from the view, which
/// must be of equal length (validate()) and outlive the encoder. With a `memo` (which must
/// outlive the encoder too), ids equal to the memo's are written as its bytes; other ids are
/// encoded once into it and copied from there.
class BulkEncoder {
 public:
  BulkEncoder(std::uint32_t version, std::uint64_t sequence, const BulkScalars& scalars,
              const InterfaceStateView& state, IdsMemo* memo = nullptr);
  BulkEncoder(std::uint32_t version, std::uint64_t sequence, const BulkScalars& scalars,
              const InterfaceForcesView& forces, IdsMemo* memo = nullptr);
  std::size_t size() const { return size_; }
  /// Writes exactly size() bytes at `out`. Returns false if an array value is not finite or
  /// a radius not > 0 (checked as the arrays are copied: copyChecked); the bytes are written
  /// all the same, and validateValues() says which value it was.
  bool write(void* out) const;

 private:
  std::uint32_t version_;
  std::uint64_t sequence_;
  BulkScalars scalars_;
  int body_;
  std::span<const std::int64_t> ids_;
  const IdsMemo* idsFrom_ = nullptr;  // the ids' bytes, when they come from a memo
  DoubleArray arrays_[5];
  std::size_t arrayCount_ = 0;
  std::size_t idsBytes_ = 0, bodyBytes_ = 0, size_ = 0;
  void measure(IdsMemo* memo);
};

}  // namespace sphdem::coupling
