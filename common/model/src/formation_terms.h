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
inline bool is_elastic(RowKind kind) { return kind == RowKind::kTerrain || kind == RowKind::kKeepOut; }
inline bool is_elastic(const InequalityRow& row) {
  return is_elastic(row.kind) || (row.elastic && (row.kind == RowKind::kHalfSpace || row.kind == RowKind::kPairLink));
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

}  // namespace formation::model::detail
