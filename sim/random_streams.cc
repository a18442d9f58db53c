#include "sim/random_streams.h"

#include <cmath>

namespace tagfleet::sim {
namespace {

// SplitMix64 finaliser: a bijective mixer, so distinct inputs never collide.
uint64_t Mix(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// FNV-1a over the stream name.
uint64_t HashName(std::string_view name) {
  uint64_t h = 0xCBF29CE484222325ull;
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

}  // namespace

uint64_t StreamSeed(uint64_t master_seed, std::string_view stream, uint64_t index) {
  return Mix(Mix(Mix(master_seed) ^ HashName(stream)) ^ Mix(index + 0x5851F42D4C957F2Dull));
}

Rng MakeStream(uint64_t master_seed, std::string_view stream, uint64_t index) {
  return Rng(StreamSeed(master_seed, stream, index));
}

double Uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double Uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * Uniform01(rng); }

uint64_t UniformIndex(Rng& rng, uint64_t n) {
  // Rejection keeps the result unbiased for any n.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do {
    x = rng();
  } while (x >= limit);
  return x % n;
}

double StandardNormal(Rng& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]: log is finite.
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double Normal(Rng& rng, double mean, double stddev) { return mean + stddev * StandardNormal(rng); }

bool Bernoulli(Rng& rng, double p) { return Uniform01(rng) < p; }

}  // namespace tagfleet::sim
