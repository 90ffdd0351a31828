#include "acceleration/AccelerationRegistry.hpp"

#include <algorithm>
#include <cctype>

#include "acceleration/Aitken_Kuttler2008.hpp"
#include "acceleration/ConstantRelaxation.hpp"
#include "acceleration/IqnIls_Degroote2009.hpp"
#include "common/Error.hpp"
#include "common/config/Schema.hpp"

namespace sphdem::coupling::acceleration {
namespace {

std::string quoted(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "\"" : ", \"") + n + "\"";
  return text;
}

[[noreturn]] void unknown(const std::string& what, const std::string& name,
                          const std::vector<std::string>& valid) {
  // The suggestion also catches preCICE's spelling ("IQN-ILS"): lower case, '-' as '_'.
  std::string spelling = name;
  for (char& c : spelling)
    c = c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string message = "unknown " + what + " \"" + name + "\"";
  if (auto close = config::closestMatch(spelling, valid))
    message += " (did you mean \"" + *close + "\"?)";
  throw ConfigError(message + "; valid: " + quoted(valid));
}

/// The keys `s` sets, to refuse those the method does not take.
std::vector<std::string> keysSet(const AccelerationSettings& s) {
  std::vector<std::string> keys;
  if (s.relaxation) keys.emplace_back("relaxation");
  if (s.minRelaxation) keys.emplace_back("min_relaxation");
  if (s.maxRelaxation) keys.emplace_back("max_relaxation");
  if (s.reusedWindows) keys.emplace_back("reused_windows");
  if (s.maxColumns) keys.emplace_back("max_columns");
  if (s.filterLimit) keys.emplace_back("filter_limit");
  if (s.scaling) keys.emplace_back("scaling");
  return keys;
}

void onlyKeys(const AccelerationSettings& s, const std::vector<std::string>& taken) {
  for (const auto& key : keysSet(s))
    if (std::find(taken.begin(), taken.end(), key) == taken.end())
      throw ConfigError("acceleration \"" + s.method + "\" has no parameter " + key +
                        "; its parameters: " + quoted(taken));
}

template <class T>
void setIf(const std::optional<T>& from, T& to) {
  if (from) to = *from;
}

std::unique_ptr<Acceleration> makeConstant(const AccelerationSettings& s) {
  onlyKeys(s, {"relaxation"});
  ConstantRelaxation::Params p;
  setIf(s.relaxation, p.relaxation);
  return std::make_unique<ConstantRelaxation>(p);
}

std::unique_ptr<Acceleration> makeAitken(const AccelerationSettings& s) {
  onlyKeys(s, {"relaxation", "min_relaxation", "max_relaxation", "scaling"});
  Aitken_Kuttler2008::Params p;
  setIf(s.relaxation, p.relaxation);
  setIf(s.minRelaxation, p.minRelaxation);
  setIf(s.maxRelaxation, p.maxRelaxation);
  if (s.scaling) p.scaling = scalingMode(*s.scaling);
  return std::make_unique<Aitken_Kuttler2008>(p);
}

std::unique_ptr<Acceleration> makeIqnIls(const AccelerationSettings& s) {
  onlyKeys(s, {"relaxation", "reused_windows", "max_columns", "filter_limit", "scaling"});
  IqnIls_Degroote2009::Params p;
  setIf(s.relaxation, p.relaxation);
  setIf(s.reusedWindows, p.reusedWindows);
  setIf(s.maxColumns, p.maxColumns);
  setIf(s.filterLimit, p.filterLimit);
  if (s.scaling) p.scaling = scalingMode(*s.scaling);
  return std::make_unique<IqnIls_Degroote2009>(p);
}

}  // namespace

const std::vector<std::string>& accelerationNames() {
  static const std::vector<std::string> names{"constant", "aitken", "iqn_ils"};
  return names;
}

const std::vector<std::string>& scalingNames() {
  static const std::vector<std::string> names{"value", "none"};
  return names;
}

std::unique_ptr<Acceleration> makeAcceleration(const AccelerationSettings& s) {
  if (s.method == "constant") return makeConstant(s);
  if (s.method == "aitken") return makeAitken(s);
  if (s.method == "iqn_ils") return makeIqnIls(s);
  unknown("acceleration", s.method, accelerationNames());
}

BlockScaling::Mode scalingMode(const std::string& name) {
  if (name == "value") return BlockScaling::Mode::Value;
  if (name == "none") return BlockScaling::Mode::None;
  unknown("scaling", name, scalingNames());
}

}  // namespace sphdem::coupling::acceleration
