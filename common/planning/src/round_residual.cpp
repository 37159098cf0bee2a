#include "formation/planning/round_residual.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formation::planning {

namespace {

using ByCoupling = std::map<CouplingKey, std::vector<double>>;

// The largest per-stage change `change(a, b)` between the two maps'
// vectors, over the stages `counts(key, k)` names; a key in one map only,
// or vectors of different lengths, count as `missing`.
template <class Counts, class Change>
double largest_change(const ByCoupling& before, const ByCoupling& after, double missing, Counts counts,
                      Change change) {
  double worst = 0;
  const auto one_sided = [&](const ByCoupling& a, const ByCoupling& b) {
    for (const auto& [key, v] : a)
      if (!b.count(key)) worst = std::max(worst, missing);
  };
  one_sided(before, after);
  one_sided(after, before);
  for (const auto& [key, a] : before) {
    const auto it = after.find(key);
    if (it == after.end()) continue;
    const std::vector<double>& b = it->second;
    if (a.size() != b.size()) {
      worst = std::max(worst, missing);
      continue;
    }
    for (size_t k = 0; k < a.size(); ++k)
      if (counts(key, k)) worst = std::max(worst, change(a[k], b[k]));
  }
  return worst;
}

double price_at(const ByCoupling& prices, const CouplingKey& key, size_t k) {
  const auto it = prices.find(key);
  return it != prices.end() && k < it->second.size() ? std::abs(it->second[k]) : 0.0;
}

}  // namespace

RoundResidual round_residual(const std::vector<Eigen::Vector3d>& plan_before,
                             const std::vector<Eigen::Vector3d>& plan_after, const ByCoupling& shares_before,
                             const ByCoupling& shares_after, const ByCoupling& prices_before,
                             const ByCoupling& prices_after, double price_floor) {
  RoundResidual r;
  if (plan_before.size() != plan_after.size()) {
    r.plan_m = std::numeric_limits<double>::infinity();
  } else {
    for (size_t k = 0; k < plan_before.size(); ++k)
      r.plan_m = std::max(r.plan_m, (plan_after[k] - plan_before[k]).norm());
  }
  // A stage counts where this side's row has a price, before or after: a
  // share or price of a row that binds on neither round moves nothing.
  const auto priced = [&](const CouplingKey& key, size_t k) {
    return std::max(price_at(prices_before, key, k), price_at(prices_after, key, k)) >= price_floor;
  };
  r.share = largest_change(shares_before, shares_after, 1.0, priced, [](double a, double b) { return std::abs(b - a); });
  r.price = largest_change(prices_before, prices_after, 1.0, priced, [price_floor](double a, double b) {
    return std::abs(b - a) / std::max({std::abs(a), std::abs(b), price_floor});
  });
  return r;
}

}  // namespace formation::planning
