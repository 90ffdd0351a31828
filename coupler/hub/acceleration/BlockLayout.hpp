#pragma once
// The layout of the vector an acceleration acts on: the concatenation of named blocks (e.g.
// "displacement" [m] then "force" [N]), each a contiguous run of values. The hub builds one per
// window; its length may change from window to window (fracture changes the interface set).
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sphdem::coupling::acceleration {

/// One named block: `size` consecutive values of one quantity in one unit.
struct Block {
  std::string name;
  std::size_t size = 0;
  bool operator==(const Block&) const = default;
};

class BlockLayout {
 public:
  BlockLayout() = default;
  /// Throws std::invalid_argument on an empty or repeated block name. A block may be empty
  /// (size 0: no interface particle this window).
  explicit BlockLayout(std::vector<Block> blocks);
  /// One block covering the whole vector.
  static BlockLayout single(std::string name, std::size_t size);

  const std::vector<Block>& blocks() const { return blocks_; }
  std::size_t blockCount() const { return blocks_.size(); }
  /// Total length: the sum of the block sizes.
  std::size_t size() const { return size_; }
  /// Index of the first value of block `b`.
  std::size_t offset(std::size_t b) const { return offsets_[b]; }
  /// Index of the block called `name`, if any.
  std::optional<std::size_t> find(std::string_view name) const;
  /// The names, quoted and comma-separated, for messages.
  std::string namesText() const;

  /// Block `b` of a vector of this layout's length.
  template <class T>
  std::span<T> slice(std::span<T> v, std::size_t b) const {
    return v.subspan(offsets_[b], blocks_[b].size);
  }

  /// Same blocks (names and sizes) in the same order: carried-over data stays meaningful.
  bool operator==(const BlockLayout& o) const { return blocks_ == o.blocks_; }

 private:
  std::vector<Block> blocks_;
  std::vector<std::size_t> offsets_;
  std::size_t size_ = 0;
};

}  // namespace sphdem::coupling::acceleration
