#pragma once
// The one place that lists the accelerations and builds one by name, e.g. from the case file
//   [coupling] acceleration = "iqn_ils", relaxation = 0.1, reused_windows = 8, ...
// An unknown name is a ConfigError listing the valid ones; a parameter the method does not
// take, or one out of range, is a ConfigError naming it. A parameter left unset takes the
// method's default (its Params' initial value).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "acceleration/Acceleration.hpp"
#include "acceleration/BlockScaling.hpp"

namespace sphdem::coupling::acceleration {

/// The parameters of every method, under their case-file keys; unset = the method's default.
struct AccelerationSettings {
  std::string method = "iqn_ils";       ///< "constant", "aitken" or "iqn_ils"
  std::optional<double> relaxation;     ///< relaxation: omega (constant), omega_0 (the others)
  std::optional<double> minRelaxation;  ///< min_relaxation (aitken)
  std::optional<double> maxRelaxation;  ///< max_relaxation (aitken)
  std::optional<int> reusedWindows;     ///< reused_windows (iqn_ils)
  std::optional<int> maxColumns;        ///< max_columns (iqn_ils)
  std::optional<double> filterLimit;    ///< filter_limit (iqn_ils)
  std::optional<std::string> scaling;   ///< scaling: "value" or "none" (aitken, iqn_ils)
};

/// Valid method names, in registry order.
const std::vector<std::string>& accelerationNames();
/// Valid scaling names ("value", "none").
const std::vector<std::string>& scalingNames();

/// The acceleration `s.method` with `s`'s parameters. Throws ConfigError (see above).
std::unique_ptr<Acceleration> makeAcceleration(const AccelerationSettings& s);

/// The scaling called `name`. Throws ConfigError listing scalingNames().
BlockScaling::Mode scalingMode(const std::string& name);

}  // namespace sphdem::coupling::acceleration
