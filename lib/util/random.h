#pragma once
// Counter-based random numbers: value j of a stream is a pure function of (seed, j), so
// parallel loops give the same numbers whatever the thread order.
#include <cmath>
#include <cstdint>

namespace bcc {

inline std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// Uniform in [0,1) from the top 53 bits.
inline double unit_double(std::uint64_t bits) { return double(bits >> 11) * (1.0 / 9007199254740992.0); }

// Standard normal number j of the stream `seed` (Box-Muller on two uniforms).
inline double normal_at(std::uint64_t seed, std::uint64_t j) {
    const std::uint64_t base = splitmix64(seed) + 2 * j;
    const double u1 = 1.0 - unit_double(splitmix64(base));  // (0,1]: log is finite
    const double u2 = unit_double(splitmix64(base + 1));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace bcc
