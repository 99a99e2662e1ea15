#pragma once
// Independent random streams from one run seed: each part of the world (the
// phantom pose, the sensor noise, the operator) draws from its own stream, so
// changing how many numbers one part draws never shifts another.

#include <cstdint>

namespace hrcscan::sim {

/// SplitMix64 of (seed, stream): a well-mixed 64-bit seed for stream `stream`.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// The streams used by sim::World.
enum SeedStream : std::uint64_t { kPhantomPose = 1, kSensorNoise = 2, kOperator = 3, kSight = 4, kTiming = 5 };

}  // namespace hrcscan::sim
