#pragma once
// Error types for problems a user can fix (config, input files, a peer's message).
// Library code throws these; only main() catches them, prints the message and exits non-zero.
// Internal invariants are plain asserts, not these.
#include <stdexcept>
#include <string>

namespace sphdem {

/// A user-caused problem. The message must say where (file, key, field), what was wrong and
/// what is allowed.
class UserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A case file that is malformed or has a key that is unknown, missing, of the wrong type or
/// out of range.
class ConfigError : public UserError {
 public:
  using UserError::UserError;
};

/// A file that cannot be opened, created or written.
class IoError : public UserError {
 public:
  using UserError::UserError;
};

/// The disk of the run directory is full (output::requireFreeSpace): a run-time failure (exit
/// 1), not an input error.
class DiskFullError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The run directory is in use by another process of the same role (config::RunLock).
class RunDirectoryBusy : public UserError {
 public:
  using UserError::UserError;
};

/// The simulation left its valid range (NaN, a particle outside the domain, density past a
/// bound). The message names the step, particle and quantity.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sphdem
