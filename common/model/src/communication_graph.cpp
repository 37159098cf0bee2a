#include "formation/model/communication_graph.h"

#include <Eigen/Eigenvalues>
#include <numeric>

namespace formation::model {

std::vector<Link> links_in_range(const std::vector<Eigen::Vector3d>& p,
                                 const std::vector<bool>& alive, double range,
                                 const LinkFilter& allowed) {
  std::vector<Link> out;
  for (size_t a = 0; a < p.size(); ++a)
    for (size_t b = a + 1; b < p.size(); ++b) {
      if (!alive[a] || !alive[b]) continue;
      const double d = (p[a] - p[b]).norm();
      if (d > range) continue;
      if (allowed && !allowed(static_cast<int>(a), static_cast<int>(b))) continue;
      out.push_back({static_cast<int>(a), static_cast<int>(b), d});
    }
  return out;
}

std::vector<Link> backbone_links(const std::vector<Eigen::Vector3d>& p,
                                 const std::vector<Link>& links) {
  const size_t n = p.size();
  std::vector<std::vector<char>> adjacent(n, std::vector<char>(n, 0));
  for (const auto& l : links) adjacent[l.a][l.b] = adjacent[l.b][l.a] = 1;
  std::vector<Link> out;
  for (const auto& l : links) {
    bool witnessed = false;
    for (size_t k = 0; k < n && !witnessed; ++k) {
      if (static_cast<int>(k) == l.a || static_cast<int>(k) == l.b) continue;
      if (!adjacent[l.a][k] || !adjacent[l.b][k]) continue;
      witnessed = (p[l.a] - p[k]).norm() < l.distance && (p[l.b] - p[k]).norm() < l.distance;
    }
    if (!witnessed) out.push_back(l);
  }
  return out;
}

int connected_components(int n, const std::vector<bool>& alive, const std::vector<Link>& links) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& l : links) parent[find(l.a)] = find(l.b);
  int count = 0;
  for (int i = 0; i < n; ++i)
    if (alive[i] && find(i) == i) ++count;
  return count;
}

double algebraic_connectivity(int n, const std::vector<bool>& alive, const std::vector<Link>& links) {
  std::vector<int> index(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (alive[i]) index[i] = m++;
  if (m < 2) return 0.0;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, m);
  for (const auto& l : links) {
    const int a = index[l.a], b = index[l.b];
    if (a < 0 || b < 0) continue;
    L(a, a) += 1;
    L(b, b) += 1;
    L(a, b) -= 1;
    L(b, a) -= 1;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L, Eigen::EigenvaluesOnly);
  const double lambda2 = eig.eigenvalues()[1];
  return lambda2 < 1e-9 ? 0.0 : lambda2;
}

}  // namespace formation::model
