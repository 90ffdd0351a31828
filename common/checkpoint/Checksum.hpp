#pragma once
// FNV-1a 64 (offset basis 14695981039346656037, prime 1099511628211): the case hash of the
// handshake, and the checksums of checkpoints (a dataset's bytes; a whole file's). Not a
// defence against a forger, who can recompute it; it catches a file changed, damaged, cut or
// put in the wrong place.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

namespace sphdem::checkpoint {

inline constexpr std::uint64_t kFnvBasis = 14695981039346656037ULL;

inline std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = kFnvBasis) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

/// 16 lower-case hex digits.
inline std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// The checksum of a whole file's bytes; nullopt if it cannot be read.
inline std::optional<std::uint64_t> fileChecksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::uint64_t h = kFnvBasis;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    h = fnv1a64(buf, static_cast<std::size_t>(in.gcount()), h);
  }
  if (in.bad()) return std::nullopt;
  return h;
}

}  // namespace sphdem::checkpoint
