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
inline bool is_elastic(RowKind kind) { return kind == RowKind::kTerrain || kind == RowKind::kKeepOut; }
inline bool is_elastic(const InequalityRow& row) { return is_elastic(row.kind) || (row.elastic && row.kind == RowKind::kHalfSpace); }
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

// Exposure E(p) = Σ φ(z_j(p)), see docs/model.md (g3).
inline Scalar3d exposure(const ExposureTerm& term, const Eigen::Vector3d& p) {
  Scalar3d out;
  const Eigen::Vector3d r = p - term.site;
  const double rho = std::max(r.norm(), 1e-6);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d drho = r / rho;
  const Eigen::Matrix3d d2rho = (I - drho * drho.transpose()) / rho;
  auto add = [&](double z, const Eigen::Vector3d& dz, const Eigen::Matrix3d& d2z) {
    const Scalar3 phi = smooth_hinge(z);
    out.value += phi.f;
    out.gradient += phi.d1 * dz;
    out.hessian += phi.d2 * dz * dz.transpose() + phi.d1 * d2z;
  };
  if (!term.has_jammer) {
    // No shield: the only protection is to leave the engagement range.
    add((term.range - rho) / kExposureLength, -drho / kExposureLength, -d2rho / kExposureLength);
    return out;
  }
  const Eigen::Vector3d axis = term.jammer - term.site;
  const double axis_len = std::max(axis.norm(), 1e-6);
  const Eigen::Vector3d e = axis / axis_len;
  // Behind the jammer: d_m = ‖p − p_m‖ − ‖p_o − p_m‖ >= 0.
  add((axis_len - rho) / kExposureLength, -drho / kExposureLength, -d2rho / kExposureLength);
  // Inside the cone: CS = (r·e)/ρ >= cos(aperture).
  const double re = r.dot(e);
  const double cs = re / rho;
  const Eigen::Vector3d dcs = e / rho - re * r / (rho * rho * rho);
  const Eigen::Matrix3d d2cs = -(e * r.transpose() + r * e.transpose()) / (rho * rho * rho) -
                               re * I / (rho * rho * rho) +
                               3 * re * r * r.transpose() / std::pow(rho, 5);
  // z = 1 about 5° outside a 10° cone.
  const double width = kConeWidth;
  add((term.cos_aperture - cs) / width, -dcs / width, -d2cs / width);
  return out;
}

}  // namespace formation::model::detail
