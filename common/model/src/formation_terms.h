#pragma once
// The pieces of FormationProblem's evaluation shared by its two files
// (formation_problem.cpp: variables, patterns, objective, Hessian;
// formation_constraints.cpp: the constraint rows and their Jacobians): the
// row kinds' families and the exposure term of the weighted sum.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "formation/model/formation_problem.h"

namespace formation::model::detail {

constexpr double kExposureLength = 100.0;  // [m] normalises distance shortfalls
constexpr double kHingeSmoothing = 0.1;
constexpr double kConeWidth = 0.02;        // cos 10° − cos 15°

inline bool is_pair(RowKind kind) {
  return kind == RowKind::kPairCollision || kind == RowKind::kPairLink;
}
// The part of p − point across the row's axis.
inline Eigen::Vector3d lateral(const InequalityRow& row, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - row.point;
  return d - row.axis.dot(d) * row.axis;
}
// A kAwayCone row's parts at p: u's part across the axis and the smoothed
// norm of it, s = √(‖u⊥‖² + ε²).
struct ConeParts {
  Eigen::Vector3d across;
  double norm;
};
inline ConeParts cone_parts(const InequalityRow& row, const Eigen::Vector3d& p) {
  const Eigen::Vector3d across = lateral(row, p);
  return {across, std::sqrt(across.squaredNorm() + row.cone_smoothing * row.cone_smoothing)};
}
// Terrain and keep-out rows give way on the stage's e, always; split,
// guard and pair-link rows on e or the fallback slack as flagged.
inline bool is_elastic(RowKind kind) { return kind == RowKind::kTerrain || kind == RowKind::kKeepOut; }
inline bool can_be_elastic(RowKind kind) {
  return kind == RowKind::kHalfSpace || kind == RowKind::kPairLink || kind == RowKind::kBall ||
         kind == RowKind::kAwayCone;
}
inline bool gives_on_fallback_slack(const InequalityRow& row) {
  return row.elastic == Elastic::kOnFallbackSlack && can_be_elastic(row.kind);
}
inline bool is_elastic(const InequalityRow& row) {
  return is_elastic(row.kind) || (row.elastic != Elastic::kRigid && can_be_elastic(row.kind));
}
inline bool is_speed(RowKind kind) {
  return kind == RowKind::kSpeedIncrease || kind == RowKind::kSpeedDecrease;
}

// The smooth hinge φ(z) = ½(z + √(z² + ε²)) ≈ max(z, 0): linear growth, so
// a UAV far outside the shield pays in proportion, with bounded gradient.
struct Scalar3 {
  double f, d1, d2;
};
inline Scalar3 smooth_hinge(double z) {
  const double e2 = kHingeSmoothing * kHingeSmoothing;
  const double r = std::sqrt(z * z + e2);
  return {0.5 * (z + r), 0.5 * (1 + z / r), 0.5 * e2 / (r * r * r)};
}

// A scalar function of a position with gradient and Hessian.
struct Scalar3d {
  double value = 0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

// How far exposure() differentiates: the objective needs the value only
// (line-search trials evaluate it most often), the gradient no Hessian.
enum class Derivatives { kValue, kGradient, kHessian };

// Exposure E(p) = Σ φ(z_j(p)), see docs/model.md (g3), with its derivatives
// up to `D` (the others left zero). Each order is computed by the same
// operations whatever D, so the three agree to the bit.
template <Derivatives D = Derivatives::kHessian>
inline Scalar3d exposure(const ExposureTerm& term, const Eigen::Vector3d& p) {
  constexpr bool kGrad = D != Derivatives::kValue, kHess = D == Derivatives::kHessian;
  Scalar3d out;
  const Eigen::Vector3d r = p - term.site;
  const double rho = std::max(r.norm(), 1e-6);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // The derivatives of z, as the orders need them.
  auto add = [&](double z, auto&& dz, auto&& d2z) {
    const Scalar3 phi = smooth_hinge(z);
    out.value += phi.f;
    if constexpr (kGrad) {
      const Eigen::Vector3d g = dz();
      out.gradient += phi.d1 * g;
      if constexpr (kHess) out.hessian += phi.d2 * g * g.transpose() + phi.d1 * d2z();
    }
  };
  const auto drho = [&]() -> Eigen::Vector3d { return r / rho; };
  const auto d2rho = [&]() -> Eigen::Matrix3d {
    const Eigen::Vector3d u = r / rho;
    return (I - u * u.transpose()) / rho;
  };
  const auto out_of_range_dz = [&]() -> Eigen::Vector3d { return -drho() / kExposureLength; };
  const auto out_of_range_d2z = [&]() -> Eigen::Matrix3d { return -d2rho() / kExposureLength; };
  if (!term.has_jammer) {
    // No shield: the only protection is to leave the engagement range.
    add((term.range - rho) / kExposureLength, out_of_range_dz, out_of_range_d2z);
    return out;
  }
  const Eigen::Vector3d axis = term.jammer - term.site;
  const double axis_len = std::max(axis.norm(), 1e-6);
  const Eigen::Vector3d e = axis / axis_len;
  // Behind the jammer: d_m = ‖p − p_m‖ − ‖p_o − p_m‖ >= 0.
  add((axis_len - rho) / kExposureLength, out_of_range_dz, out_of_range_d2z);
  // Inside the cone: CS = (r·e)/ρ >= cos(aperture).
  const double re = r.dot(e);
  const double cs = re / rho;
  // z = 1 about 5° outside a 10° cone.
  const double width = kConeWidth;
  add((term.cos_aperture - cs) / width,
      [&]() -> Eigen::Vector3d {
        const Eigen::Vector3d dcs = e / rho - re * r / (rho * rho * rho);
        return -dcs / width;
      },
      [&]() -> Eigen::Matrix3d {
        const Eigen::Matrix3d d2cs = -(e * r.transpose() + r * e.transpose()) / (rho * rho * rho) -
                                     re * I / (rho * rho * rho) + 3 * re * r * r.transpose() / std::pow(rho, 5);
        return -d2cs / width;
      });
  return out;
}

// The shielded exposure as a function of both positions, the exposed UAV's
// p and the shielding jammer's o (a shield coupled to the jammer's
// variable: Scenario::shield). `term.has_jammer` must hold; term.jammer is
// ignored. Gradient and Hessian are over (p, o), p first. With u = r/ρ,
// r = p − p_m, e = a/L, a = o − p_m and f = u·e the cone's cosine:
//   ∇_p f = (I − uuᵀ)e/ρ,  ∇_o f = (I − eeᵀ)u/L,
//   ∇²_po f = (I − uuᵀ)(I − eeᵀ)/(ρL),
//   ∇²_pp f = −(euᵀ + ueᵀ + f I − 3f uuᵀ)/ρ²  (and ∇²_oo f with p, o swapped),
// and the distance shortfall (L − ρ)/ℓ is separable in p and o.
struct Scalar6d {
  double value = 0;
  Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();
};
inline Scalar6d shielded_exposure(const ExposureTerm& term, const Eigen::Vector3d& p, const Eigen::Vector3d& o) {
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  Scalar6d out;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d r = p - term.site, a = o - term.site;
  const double rho = std::max(r.norm(), 1e-6), len = std::max(a.norm(), 1e-6);
  const Eigen::Vector3d u = r / rho, e = a / len;
  const Eigen::Matrix3d pu = I - u * u.transpose(), pe = I - e * e.transpose();
  auto add = [&](double z, const Vector6d& dz, const Matrix6d& d2z) {
    const Scalar3 phi = smooth_hinge(z);
    out.value += phi.f;
    out.gradient += phi.d1 * dz;
    out.hessian += phi.d2 * dz * dz.transpose() + phi.d1 * d2z;
  };
  // Behind the jammer: (L − ρ)/ℓ.
  Vector6d dz;
  dz << -u / kExposureLength, e / kExposureLength;
  Matrix6d d2z = Matrix6d::Zero();
  d2z.topLeftCorner<3, 3>() = -pu / (rho * kExposureLength);
  d2z.bottomRightCorner<3, 3>() = pe / (len * kExposureLength);
  add((len - rho) / kExposureLength, dz, d2z);
  // Inside the cone: (cos(aperture) − f)/width.
  const double f = u.dot(e);
  const double width = kConeWidth;
  dz << -(pu * e) / (rho * width), -(pe * u) / (len * width);
  d2z.topLeftCorner<3, 3>() =
      (e * u.transpose() + u * e.transpose() + f * I - 3 * f * u * u.transpose()) / (rho * rho * width);
  d2z.bottomRightCorner<3, 3>() =
      (u * e.transpose() + e * u.transpose() + f * I - 3 * f * e * e.transpose()) / (len * len * width);
  d2z.topRightCorner<3, 3>() = -pu * pe / (rho * len * width);
  d2z.bottomLeftCorner<3, 3>() = d2z.topRightCorner<3, 3>().transpose();
  add((term.cos_aperture - f) / width, dz, d2z);
  return out;
}

}  // namespace formation::model::detail
