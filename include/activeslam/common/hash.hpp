#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace activeslam {

/// FNV-1a 64-bit, folded over raw bytes: cheap fingerprints of trajectories and scans.
inline std::uint64_t fnv1a(const void* data, std::size_t n,
                           std::uint64_t h = 14695981039346656037ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

/// "0x" and 16 hex digits: hashes as strings (JSON readers holding numbers as doubles would
/// round them; model cards quote them).
inline std::string hex64(std::uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace activeslam
