#pragma once
// A uniform draw in [lo, hi), shared by the model's property tests.

#include <random>

namespace formation::fixtures {

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace formation::fixtures
