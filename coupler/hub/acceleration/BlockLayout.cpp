#include "acceleration/BlockLayout.hpp"

#include <stdexcept>

namespace sphdem::coupling::acceleration {

BlockLayout::BlockLayout(std::vector<Block> blocks) : blocks_(std::move(blocks)) {
  offsets_.reserve(blocks_.size());
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    if (blocks_[b].name.empty())
      throw std::invalid_argument("BlockLayout: block " + std::to_string(b) + " has no name");
    for (std::size_t c = 0; c < b; ++c)
      if (blocks_[c].name == blocks_[b].name)
        throw std::invalid_argument("BlockLayout: block \"" + blocks_[b].name + "\" appears twice");
    offsets_.push_back(size_);
    size_ += blocks_[b].size;
  }
}

BlockLayout BlockLayout::single(std::string name, std::size_t size) {
  return BlockLayout({Block{std::move(name), size}});
}

std::optional<std::size_t> BlockLayout::find(std::string_view name) const {
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    if (blocks_[b].name == name) return b;
  return std::nullopt;
}

std::string BlockLayout::namesText() const {
  std::string text;
  for (const auto& b : blocks_) text += (text.empty() ? "\"" : ", \"") + b.name + "\"";
  return text.empty() ? "(none)" : text;
}

}  // namespace sphdem::coupling::acceleration
