#pragma once
// FNV-1a 64-bit checksum, used to check that large samples arrive intact.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace flexmdo {

inline constexpr std::uint64_t kFnvOffset = 14695981039346656037ULL;

/// Continues an FNV-1a 64 hash over `size` bytes.
std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t hash = kFnvOffset);

/// FNV-1a over the bytes of a vector of doubles.
inline std::uint64_t fnv1a(const std::vector<double>& values, std::uint64_t hash = kFnvOffset) {
  return fnv1a(values.data(), values.size() * sizeof(double), hash);
}

}  // namespace flexmdo
