#include "acceleration/Acceleration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/Error.hpp"

namespace sphdem::coupling::acceleration {
namespace {

void checkLength(std::string_view who, std::string_view what, std::size_t got, std::size_t want) {
  if (got != want)
    throw std::invalid_argument(std::string(who) + ": " + std::string(what) + " has " +
                                std::to_string(got) + " values, the window's layout " +
                                std::to_string(want));
}

void checkFinite(std::string_view who, std::string_view what, const BlockLayout& layout,
                 std::span<const double> v) {
  for (std::size_t b = 0; b < layout.blockCount(); ++b) {
    const auto block = layout.slice(v, b);
    for (std::size_t i = 0; i < block.size(); ++i)
      if (!std::isfinite(block[i]))
        throw NumericalError(std::string(who) + ": " + std::string(what) + " block \"" +
                             layout.blocks()[b].name + "\" value " + std::to_string(i) + " is " +
                             std::to_string(block[i]));
  }
}

}  // namespace

void Acceleration::beginWindow(const BlockLayout& layout) {
  // An abandoned window or another layout: nothing gathered so far describes this window.
  if (inWindow_ || (hasLayout_ && !(layout == layout_))) doDiscardHistory();
  layout_ = layout;
  hasLayout_ = true;
  inWindow_ = true;
  iteration_ = 0;
  doBeginWindow();
}

void Acceleration::check(std::string_view call, std::span<const double> input,
                         std::span<const double> output) const {
  if (!inWindow_)
    throw std::logic_error(std::string(name()) + ": " + std::string(call) +
                           " outside a window (call beginWindow() first)");
  checkLength(name(), "input", input.size(), layout_.size());
  checkLength(name(), "output", output.size(), layout_.size());
  checkFinite(name(), "input", layout_, input);
  checkFinite(name(), "output", layout_, output);
}

void Acceleration::update(std::span<const double> input, std::span<const double> output,
                          std::span<double> next) {
  check("update()", input, output);
  checkLength(name(), "next", next.size(), layout_.size());
  doUpdate(input, output, next);
  ++iteration_;
}

void Acceleration::endWindow(std::span<const double> input, std::span<const double> output) {
  check("endWindow()", input, output);
  doEndWindow(input, output);
  inWindow_ = false;
}

void Acceleration::discardHistory() {
  doDiscardHistory();
}

}  // namespace sphdem::coupling::acceleration
