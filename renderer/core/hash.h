#pragma once
// The project's one hash module: FNV-1a for checksums and short keys, and a 128-bit digest of
// byte strings for keys that must not collide by accident (program cache files, ETags).
// Not cryptographic: nothing here defends against a crafted collision.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tpps {

inline constexpr std::uint64_t kFnvBasis = 0xcbf29ce484222325ull;

/// FNV-1a (64-bit) of `size` bytes, continuing from `state`: each step is a bijection of the
/// state, so any one changed byte changes the result.
std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t state = kFnvBasis);
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state = kFnvBasis) {
  return fnv1a64(bytes.data(), bytes.size(), state);
}

/// A 128-bit digest of `parts`, each length-prefixed (("ab", "c") and ("a", "bc") differ): two
/// independent 64-bit lanes, FNV-1a finished by splitmix64's finalizer, and a word-wise
/// multiply-mix.
std::array<std::uint64_t, 2> digest128(const std::vector<std::string_view>& parts);

/// `value` as 16 lower-case hex digits.
std::string hex64(std::uint64_t value);

}  // namespace tpps
