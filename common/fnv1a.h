#pragma once

// FNV-1a, 64 bit: a stable hash of bytes, the same on every platform and run.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace warmstart {

inline constexpr uint64_t kFnv1a64OffsetBasis = 14695981039346656037ull;  // the standard one

inline uint64_t Fnv1a64(std::string_view bytes, uint64_t offset_basis = kFnv1a64OffsetBasis) {
  uint64_t hash = offset_basis;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

// 16 lowercase hex digits.
inline std::string Hex16(uint64_t value) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(value));
  return hex;
}

}  // namespace warmstart
