#pragma once
// The communication graph G = (V, E) of §3: an undirected link between two
// live UAVs within R_comm of each other (and not cut), its connected
// components, the algebraic connectivity λ2 of its Laplacian, and the
// backbone of links the formation is constrained to keep.

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace formation::model {

struct Link {
  int a = 0, b = 0;  // indices, a < b
  double distance = 0;
};

// Optional veto, e.g. a link cut by fault injection: return false to drop it.
using LinkFilter = std::function<bool(int a, int b)>;

std::vector<Link> links_in_range(const std::vector<Eigen::Vector3d>& positions,
                                 const std::vector<bool>& alive, double range,
                                 const LinkFilter& allowed = {});

// Relative neighbourhood graph of the links: (a, b) is kept unless some k
// linked to both is closer to each of them than they are to each other.
// It contains the Euclidean minimum spanning tree (so it is connected when
// the graph is) and each UAV can compute its own edges from one-hop data.
std::vector<Link> backbone_links(const std::vector<Eigen::Vector3d>& positions,
                                 const std::vector<Link>& links);

int connected_components(int n, const std::vector<bool>& alive, const std::vector<Link>& links);
// λ2 of the unit-weight Laplacian over the live vertices (0 when
// disconnected; 0 for a single live vertex by convention).
double algebraic_connectivity(int n, const std::vector<bool>& alive, const std::vector<Link>& links);

}  // namespace formation::model
