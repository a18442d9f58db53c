#ifndef TAGFLEET_SIM_RANDOM_STREAMS_H_
#define TAGFLEET_SIM_RANDOM_STREAMS_H_

#include <cstdint>
#include <random>
#include <string_view>

namespace tagfleet::sim {

// The one generator type of the simulator. Its output sequence is fixed by the C++ standard, so a
// seed gives the same data on every platform as long as only the functions below turn raw numbers
// into doubles (the standard distributions are implementation-defined).
using Rng = std::mt19937_64;

// Seed of an independent sub-stream: one per purpose ("tags", "path", ...) and per index (robot
// number). Components draw from their own stream, so adding a robot, or a draw in one component,
// leaves every other stream unchanged.
uint64_t StreamSeed(uint64_t master_seed, std::string_view stream, uint64_t index = 0);
Rng MakeStream(uint64_t master_seed, std::string_view stream, uint64_t index = 0);

// Uniform in [0, 1) with 53 random bits.
double Uniform01(Rng& rng);
// Uniform in [lo, hi).
double Uniform(Rng& rng, double lo, double hi);
// Uniform integer in [0, n), n > 0.
uint64_t UniformIndex(Rng& rng, uint64_t n);
// Standard normal by Box-Muller (one value per call; the second is discarded for simplicity).
double StandardNormal(Rng& rng);
double Normal(Rng& rng, double mean, double stddev);
bool Bernoulli(Rng& rng, double p);

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_RANDOM_STREAMS_H_
