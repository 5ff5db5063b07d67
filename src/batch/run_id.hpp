#pragma once
// Stable run ids and per-run seeds: an id is the FNV-1a 64 hash of a run's resolved scenario
// document (its canonical JSON dump, keys sorted), printed as 16 hex digits; a run's seed mixes
// the sweep seed with the id (splitmix64). Neither depends on the order, the jobs or the shard.
#include <cstdint>
#include <string>

namespace hexmpc::batch {

inline std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// One step of splitmix64: a well-mixed 64-bit function of its input.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

inline std::string hex16(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = kDigits[v & 0xf];
  return s;
}

inline std::uint64_t run_seed(std::uint64_t sweep_seed, const std::string& id) {
  return splitmix64(sweep_seed ^ splitmix64(fnv1a64(id)));
}

/// The /sensors/seed a run gets with "sensor_seed": "per_run": the top 53 bits of its seed, the
/// range of integers JSON readers keep exactly (a scenario's seed is at most 2^53 - 1).
inline std::uint64_t per_run_sensor_seed(std::uint64_t seed) { return seed >> 11; }

}  // namespace hexmpc::batch
