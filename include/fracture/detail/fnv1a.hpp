#pragma once
// FNV-1a (Fowler, Noll & Vo; the 64-bit parameters of draft-eastlake-fnv): the hash of pieces and
// of whole drops, byte by byte, so it is the same on every platform of one byte order.

#include <cstddef>
#include <cstdint>

namespace fracture::detail {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

/// `h` extended by `size` bytes at `data`.
inline std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t size) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * kFnvPrime;
  return h;
}

/// `h` extended by the 8 bytes of `v`, least significant first.
inline std::uint64_t fnv1a_u64(std::uint64_t h, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * kFnvPrime;
  return h;
}

}  // namespace fracture::detail
