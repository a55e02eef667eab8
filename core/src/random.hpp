#pragma once
// Counter-based random numbers (Random123's Philox4x64-10): a draw is a pure function of
// (seed, particle id, event counter), so results do not depend on loop order or on how the box
// is split across processes. Streams separate the uses of one seed.
#include <Random123/philox.h>

#include <cstdint>

namespace rodbead {

enum class RandomStream : std::uint64_t { plate_noise = 1, initial_condition = 2, sweep_order = 3 };

// Four 64-bit words for (seed, stream, id, counter).
inline r123::Philox4x64::ctr_type random_words(std::uint64_t seed, RandomStream stream,
                                               std::uint64_t id, std::uint64_t counter) {
  r123::Philox4x64 philox;
  const r123::Philox4x64::ctr_type ctr = {{counter, id, std::uint64_t(stream), 0}};
  const r123::Philox4x64::key_type key = {{seed, 0x726f64626561640aull}}; // "rodbead\n"
  return philox(ctr, key);
}

// Uniform double in [0, 1) from a 64-bit word (53 significant bits).
inline double unit_interval(std::uint64_t word) {
  return double(word >> 11) * 0x1.0p-53;
}

// The noise sign eta = +-1 with equal probability.
inline double random_sign(std::uint64_t seed, std::uint64_t id, std::uint64_t counter) {
  return (random_words(seed, RandomStream::plate_noise, id, counter)[0] & 1u) ? 1.0 : -1.0;
}

} // namespace rodbead
