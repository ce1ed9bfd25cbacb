#include "renderer/core/hash.h"

#include <cstdio>
#include <cstring>

namespace tpps {

namespace {
constexpr std::uint64_t kFnvPrime = 0x100000001b3ull;

std::uint64_t mix64(std::uint64_t z) {  // splitmix64's finalizer
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t state) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) state = (state ^ p[i]) * kFnvPrime;
  return state;
}

std::array<std::uint64_t, 2> digest128(const std::vector<std::string_view>& parts) {
  std::uint64_t a = kFnvBasis, b = 0x9e3779b97f4a7c15ull;
  for (std::string_view part : parts) {
    const std::uint64_t length = part.size();
    a = fnv1a64(&length, sizeof length, a);
    a = fnv1a64(part.data(), part.size(), a);
    b = mix64(b ^ length);
    std::size_t i = 0;
    for (; i + 8 <= part.size(); i += 8) {
      std::uint64_t word;
      std::memcpy(&word, part.data() + i, 8);
      b = mix64(b ^ word) + i;
    }
    std::uint64_t tail = 0;
    if (i < part.size()) std::memcpy(&tail, part.data() + i, part.size() - i);
    b = mix64(b ^ tail ^ 0xff);
  }
  return {mix64(a), b};
}

std::string hex64(std::uint64_t value) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value));
  return buf;
}

}  // namespace tpps
