// FormationProblem's constraint rows: the dynamics (equalities) and the
// inequality rows of every kind, with their Jacobians in the patterns
// build_patterns() fixed.
#include <cmath>

#include "formation/model/formation_problem.h"
#include "formation/model/threat_geometry.h"
#include "formation_terms.h"

namespace formation::model {

using namespace detail;

bool FormationProblem::equalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> h) {
  const double dt = data_.dt;
  for (int k = 0; k < data_.horizon; ++k)
    for (int i = 0; i < n_; ++i) {
      const int o = var(k, i);
      const Eigen::Vector4d prev =
          k > 0 ? Eigen::Vector4d(x.segment<4>(var(k - 1, i) + kPx)) : data_.vehicles[i].state0;
      const double v = x[o + kV], psi = prev[3];
      const Eigen::Vector4d f(v * std::cos(psi), v * std::sin(psi), x[o + kVz], x[o + kOmega]);
      h.segment<4>(eq(k, i)) = x.segment<4>(o + kPx) - prev - dt * f;
    }
  return h.allFinite();
}

bool FormationProblem::equality_jacobian(const Eigen::VectorXd& x,
                                         Eigen::Ref<Eigen::VectorXd> values) {
  const double dt = data_.dt;
  int n = 0;
  for (int k = 0; k < data_.horizon; ++k)
    for (int i = 0; i < n_; ++i) {
      const int o = var(k, i);
      const bool has_prev = k > 0;
      const double psi = has_prev ? x[var(k - 1, i) + kPsi] : psi0(i);
      const double v = x[o + kV], c = std::cos(psi), s = std::sin(psi);
      values[n++] = 1;
      values[n++] = -dt * c;
      if (has_prev) {
        values[n++] = -1;
        values[n++] = dt * v * s;
      }
      values[n++] = 1;
      values[n++] = -dt * s;
      if (has_prev) {
        values[n++] = -1;
        values[n++] = -dt * v * c;
      }
      values[n++] = 1;
      values[n++] = -dt;
      if (has_prev) values[n++] = -1;
      values[n++] = 1;
      values[n++] = -dt;
      if (has_prev) values[n++] = -1;
    }
  return values.allFinite();
}

bool FormationProblem::inequalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) {
  for (size_t r = 0; r < data_.rows.size(); ++r) {
    const InequalityRow& row = data_.rows[r];
    const int o = var(row.stage, row.vehicle);
    const Eigen::Vector3d p = x.segment<3>(o + kPx);
    double value = 0;
    switch (row.kind) {
      case RowKind::kSpeedIncrease:
        value = x[o + kV] - x[var(row.stage - 1, row.vehicle) + kV] - data_.limits.dv_max;
        break;
      case RowKind::kSpeedDecrease:
        value = x[var(row.stage - 1, row.vehicle) + kV] - x[o + kV] - data_.limits.dv_max;
        break;
      case RowKind::kTerrain:
        value = footprints_[row.mountain].value(p.x(), p.y()) - p.z() / row.bound - x[o + kE];
        break;
      case RowKind::kKeepOut:
        value = 1 - (p - row.point).squaredNorm() / (row.bound * row.bound) - x[o + kE];
        break;
      case RowKind::kHalfSpace:
        value = (row.point.dot(p) - row.bound) / row.scale;
        break;
      case RowKind::kBall:
        value = ((p - row.point).squaredNorm() / (row.bound * row.bound) - 1) / row.scale;
        break;
      case RowKind::kLateral:
        value = lateral(row, p).squaredNorm() / (row.bound * row.bound) - 1;
        break;
      case RowKind::kPairCollision:
        value = 1 - (p - x.segment<3>(var(row.stage, row.other) + kPx)).squaredNorm() /
                        (row.bound * row.bound);
        break;
      case RowKind::kPairLink:
        value = (p - x.segment<3>(var(row.stage, row.other) + kPx)).squaredNorm() /
                    (row.bound * row.bound) -
                1;
        break;
      case RowKind::kAwayCone: {
        const ConeParts c = cone_parts(row, p);
        const double cos_a = std::sqrt(1 - row.cone_sin * row.cone_sin);
        value = (row.cone_sin * c.norm + cos_a * row.axis.dot(p - row.point)) / row.bound / row.scale;
        break;
      }
    }
    // Rows elastic by their flag; terrain and keep-out took their e above.
    if (is_elastic(row) && !is_elastic(row.kind)) value -= x[slack_of(row)];
    g[static_cast<int>(r)] = value;
  }
  return g.allFinite();
}

bool FormationProblem::inequality_jacobian(const Eigen::VectorXd& x,
                                           Eigen::Ref<Eigen::VectorXd> values) {
  for (size_t r = 0; r < data_.rows.size(); ++r) {
    const InequalityRow& row = data_.rows[r];
    const int o = var(row.stage, row.vehicle);
    const Eigen::Vector3d p = x.segment<3>(o + kPx);
    double* v = values.data() + ineq_offset_[r];
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    switch (row.kind) {
      case RowKind::kSpeedIncrease:
        v[0] = 1;
        v[1] = -1;
        continue;
      case RowKind::kSpeedDecrease:
        v[0] = -1;
        v[1] = 1;
        continue;
      case RowKind::kTerrain: {
        const SmoothValue2 S = footprints_[row.mountain].indicator(p.x(), p.y());
        d << S.gradient, -1.0 / row.bound;
        break;
      }
      case RowKind::kKeepOut:
        d = -2 * (p - row.point) / (row.bound * row.bound);
        break;
      case RowKind::kHalfSpace:
        d = row.point / row.scale;
        break;
      case RowKind::kBall:
        d = 2 * (p - row.point) / (row.bound * row.bound) / row.scale;
        break;
      case RowKind::kLateral:
        d = 2 * lateral(row, p) / (row.bound * row.bound);  // (I − aaᵀ) is a projector
        break;
      case RowKind::kPairCollision:
      case RowKind::kPairLink: {
        const double sign = row.kind == RowKind::kPairLink ? 1.0 : -1.0;
        d = sign * 2 * (p - x.segment<3>(var(row.stage, row.other) + kPx)) /
            (row.bound * row.bound);
        // The partner's positions follow this vehicle's e when the row has one
        // (the pattern's order, formation_problem.cpp).
        const int partner = is_elastic(row) ? 4 : 3;
        for (int c = 0; c < 3; ++c) v[partner + c] = -d[c];
        break;
      }
      case RowKind::kAwayCone: {
        const ConeParts c = cone_parts(row, p);
        const double cos_a = std::sqrt(1 - row.cone_sin * row.cone_sin);
        d = (row.cone_sin * c.across / c.norm + cos_a * row.axis) / row.bound / row.scale;  // ∂s/∂p = u⊥ / s
        break;
      }
    }
    for (int c = 0; c < 3; ++c) v[c] = d[c];
    if (is_elastic(row)) v[3] = -1;
  }
  return values.allFinite();
}

}  // namespace formation::model
