#include "formation/model/limits.h"

#include "formation/model/wire_bounds.h"

#include <cmath>

namespace formation::model::limits {

namespace {
std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}
}  // namespace

std::optional<Refusal> check_point(const Eigen::Vector3d& p) {
  for (int k = 0; k < 2; ++k)
    if (!(std::abs(p[k]) <= kHorizontalM))
      return Refusal{k == 0 ? "[0]" : "[1]",
                     "must be within " + number(kHorizontalM) + " m of the origin (the model's flat frame), got " +
                         number(p[k])};
  if (!(p.z() >= kAltitudeMinM && p.z() <= kAltitudeMaxM))
    return Refusal{"[2]", "an altitude must be in [" + number(kAltitudeMinM) + ", " + number(kAltitudeMaxM) +
                              "] m (the energy model's air), got " + number(p.z())};
  return std::nullopt;
}

std::optional<Refusal> check_threat(const Threat& t) {
  const auto length = [](const char* field, double v, bool zero_ok) -> std::optional<Refusal> {
    if (!std::isfinite(v)) return Refusal{field, "must be finite"};
    if (zero_ok ? v < 0 : !(v > 0))
      return Refusal{field, std::string(zero_ok ? "must not be negative" : "must be positive") + ", got " + number(v)};
    if (v > kLengthM) return Refusal{field, "must be at most " + number(kLengthM) + " m, got " + number(v)};
    return std::nullopt;
  };
  if (t.id.empty()) return Refusal{"id", "must not be empty"};
  if (t.id.size() > wire::kThreatIdChars) {
    std::string what = t.id.substr(0, 16);
    what.insert(0, 1, '\'');
    what += "...' ";
    what += wire::past_bound(t.id.size(), "characters", wire::bound_of("Threat", "id"));
    return Refusal{"id", what};
  }
  if (std::isnan(t.appear_at) || std::isinf(t.appear_at)) return Refusal{"appear_at", "must be finite"};
  if (std::isnan(t.disappear_at) || !(t.disappear_at > t.appear_at))
    return Refusal{"disappear_at", "must be later than appear_at"};
  switch (t.kind) {
    case ThreatKind::kRadar:
    case ThreatKind::kMissile: {
      if (auto r = check_point(t.position)) return Refusal{"position" + r->field, r->what};
      if (auto r = length("range", t.range, false)) return r;
      if (t.kind == ThreatKind::kRadar) {
        if (auto r = length("jammed_range", t.jammed_range, true)) return r;
        if (t.jammed_range > t.range) return Refusal{"jammed_range", "must not exceed range"};
      } else if (!(t.aperture_deg > 0 && t.aperture_deg < 90)) {
        return Refusal{"aperture_deg", "must be in (0, 90), got " + number(t.aperture_deg)};
      }
      break;
    }
    case ThreatKind::kMountain: {
      if (auto r = check_point({t.center.x(), t.center.y(), 0.0}); r && r->field != "[2]")
        return Refusal{"center" + r->field, r->what};
      if (auto r = length("radius", t.radius, false)) return r;
      if (t.sides < 3 || t.sides > 64) return Refusal{"sides", "must be in [3, 64], got " + std::to_string(t.sides)};
      // No cap from the sample terrain: any real mountain, and a wall up to
      // the ceiling the formation has to fly around.
      if (!std::isfinite(t.height) || !(t.height > 0) || t.height > kAltitudeMaxM)
        return Refusal{"height", "must be in (0, " + number(kAltitudeMaxM) + "] m, got " + number(t.height)};
      if (!std::isfinite(t.rotation_deg)) return Refusal{"rotation_deg", "must be finite"};
      break;
    }
  }
  return std::nullopt;
}

}  // namespace formation::model::limits
