#pragma once
// Between the model's types and the wire types of idl/formation.idl. What
// comes off the wire is checked before it reaches the model: a sample with
// a NaN, an unknown kind or impossible geometry is refused with the reason.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "formation.h"
#include "formation/model/scenario.h"

namespace formation::dds {

msg::Vec3 to_msg(const Eigen::Vector3d& p);
Eigen::Vector3d from_msg(const msg::Vec3& v);
bool finite(const msg::Vec3& v);

// The threat as published at simulated time `t` (sets `active`).
msg::Threat to_msg(const model::Threat& threat, double t, int order, int revision, int map_size);

// The threat a sample describes, or the reason it cannot be used.
struct ThreatOrError {
  std::optional<model::Threat> threat;
  std::string error;
};
ThreatOrError from_msg(const msg::Threat& sample);

}  // namespace formation::dds
