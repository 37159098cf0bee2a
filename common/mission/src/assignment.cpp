#include "formation/mission/assignment.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace formation::mission {

std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  if (n > m) throw std::invalid_argument("min_cost_assignment: more rows than columns");
  if (!cost.allFinite()) throw std::invalid_argument("min_cost_assignment: a cost is not finite");
  // Kuhn–Munkres with row and column potentials u, v (1-based; column 0
  // is the virtual start). Each row is added by a shortest augmenting path
  // in the reduced costs cost(i, j) − u_i − v_j ≥ 0.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> row_of(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<double> min_reduced(m + 1, inf);
    std::vector<bool> used(m + 1, false);
    do {
      used[j0] = true;
      const int i0 = row_of[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < min_reduced[j]) min_reduced[j] = reduced, way[j] = j0;
        if (min_reduced[j] < delta) delta = min_reduced[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          min_reduced[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column(n, -1);
  for (int j = 1; j <= m; ++j)
    if (row_of[j] > 0) column[row_of[j] - 1] = j - 1;
  return column;
}

Assignment initial_assignment(const model::Scenario& s) {
  std::set<int> all;
  for (const auto& uav : s.uavs) all.insert(uav.id);
  return assign(s, all, 0);
}

Assignment assign(const model::Scenario& s, const std::set<int>& wanted, int epoch) {
  Assignment a;
  a.epoch = epoch;
  std::vector<int> members;  // scenario indices, in file order
  for (size_t u = 0; u < s.uavs.size(); ++u)
    if (wanted.count(s.uavs[u].id)) members.push_back(static_cast<int>(u)), a.members.insert(s.uavs[u].id);

  // 1. The |members| file slots nearest the leader (ties: file order).
  std::vector<int> slots(s.uavs.size());
  std::iota(slots.begin(), slots.end(), 0);
  std::stable_sort(slots.begin(), slots.end(),
                   [&](int x, int y) { return s.uavs[x].slot.norm() < s.uavs[y].slot.norm(); });
  slots.resize(members.size());
  std::sort(slots.begin(), slots.end());
  Eigen::MatrixXd cost(members.size(), slots.size());
  for (size_t i = 0; i < members.size(); ++i)
    for (size_t c = 0; c < slots.size(); ++c) {
      const model::UavSpec& uav = s.uavs[members[i]];
      const model::UavSpec& owner = s.uavs[slots[c]];
      cost(i, c) = (uav.slot - owner.slot).norm() + (uav.role == owner.role ? 0.0 : kRoleMismatch);
    }
  const std::vector<int> column = members.empty() ? std::vector<int>{} : min_cost_assignment(cost);
  for (size_t i = 0; i < members.size(); ++i) a.slots[s.uavs[members[i]].id] = s.uavs[slots[column[i]]].slot;

  // 2. Targets: the file's, then the orphans of the jammers that left.
  for (int u : members)
    if (s.uavs[u].role != model::Role::kReconnaissance) a.targets[s.uavs[u].id] = s.uavs[u].targets;
  const auto covered = [&](const std::string& threat) {
    for (const auto& [id, targets] : a.targets)
      if (std::find(targets.begin(), targets.end(), threat) != targets.end()) return true;
    return false;
  };
  for (const model::UavSpec& gone : s.uavs) {
    if (a.members.count(gone.id) || gone.role == model::Role::kReconnaissance) continue;
    for (const std::string& threat : gone.targets) {
      if (covered(threat)) continue;
      int best = -1;
      for (int u : members) {
        const model::UavSpec& cand = s.uavs[u];
        if (cand.role != gone.role) continue;
        if (best < 0) {
          best = u;
          continue;
        }
        const size_t n_c = a.targets[cand.id].size(), n_b = a.targets[s.uavs[best].id].size();
        const double d_c = (a.slots[cand.id] - gone.slot).norm(), d_b = (a.slots[s.uavs[best].id] - gone.slot).norm();
        if (n_c < n_b || (n_c == n_b && d_c < d_b)) best = u;  // members ascend in file order: ties keep the first
      }
      if (best >= 0) a.targets[s.uavs[best].id].push_back(threat);
      else a.uncovered.push_back(threat);
    }
  }
  return a;
}

void apply_assignment(const Assignment& a, model::Scenario& s) {
  for (model::UavSpec& uav : s.uavs) {
    uav.member = a.members.count(uav.id) > 0;
    if (const auto it = a.slots.find(uav.id); it != a.slots.end()) uav.slot = it->second;
    if (const auto it = a.targets.find(uav.id); it != a.targets.end()) uav.targets = it->second;
  }
}

void record_assignment(const model::UavSpec& flown, int epoch, model::TrajectoryRow& row) {
  row.epoch = epoch;
  row.member = flown.member;
  row.slot = flown.slot;
  row.targets = flown.targets;
}

std::string describe(const Assignment& a) {
  std::ostringstream out;
  out << "members";
  for (int id : a.members) out << ' ' << id;
  out << "; slots";
  for (const auto& [id, q] : a.slots) out << ' ' << id << ":(" << q.x() << ',' << q.y() << ',' << q.z() << ')';
  out << "; targets";
  for (const auto& [id, targets] : a.targets) {
    out << ' ' << id << ':';
    for (size_t k = 0; k < targets.size(); ++k) out << (k ? "+" : "") << targets[k];
  }
  if (!a.uncovered.empty()) {
    out << "; uncovered";
    for (const auto& t : a.uncovered) out << ' ' << t;
  }
  return out.str();
}

}  // namespace formation::mission
