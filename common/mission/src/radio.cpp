#include "formation/mission/radio.h"

#include <cmath>
#include <stdexcept>

namespace formation::mission {

namespace {
void check_probability(double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("a loss probability must be in [0, 1]");
}
// SplitMix64's finaliser: every input bit moves every output bit.
std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}
}  // namespace

void Radio::set_loss(int a, int b, double p) {
  check_probability(p);
  loss_[ordered(a, b)] = p;
}

void Radio::set_loss_all(double p) {
  check_probability(p);
  loss_all_ = p;
  loss_.clear();
}

double Radio::loss(int a, int b) const {
  const auto it = loss_.find(ordered(a, b));
  return it != loss_.end() ? it->second : loss_all_;
}

bool Radio::lossless() const {
  if (loss_all_ > 0.0) return false;
  for (const auto& [pair, p] : loss_)
    if (p > 0.0) return false;
  return true;
}

bool Radio::drops(int receiver, int sender, Channel channel, int step, int round) const {
  const double p = loss(receiver, sender);
  if (p <= 0.0) return false;
  if (p >= 1.0) return true;
  std::uint64_t h = mix(seed_, static_cast<std::uint64_t>(static_cast<std::uint32_t>(receiver)));
  h = mix(h, static_cast<std::uint32_t>(sender));
  h = mix(h, static_cast<std::uint64_t>(channel));
  h = mix(h, static_cast<std::uint32_t>(step));
  h = mix(h, static_cast<std::uint32_t>(round + 1));
  return static_cast<double>(h >> 11) * 0x1.0p-53 < p;
}

}  // namespace formation::mission
