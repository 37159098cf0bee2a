#include "formation/dds/conversions.h"

#include <cmath>

namespace formation::dds {

msg::Vec3 to_msg(const Eigen::Vector3d& p) {
  msg::Vec3 v;
  v.x(p.x());
  v.y(p.y());
  v.z(p.z());
  return v;
}

Eigen::Vector3d from_msg(const msg::Vec3& v) { return {v.x(), v.y(), v.z()}; }

bool finite(const msg::Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

msg::Threat to_msg(const model::Threat& t, double time, int order, int revision, int map_size) {
  msg::Threat m;
  m.id(t.id);
  m.kind(model::to_string(t.kind));
  if (t.kind == model::ThreatKind::kMountain) m.position(to_msg({t.center.x(), t.center.y(), 0.0}));
  else m.position(to_msg(t.position));
  m.range(t.range);
  m.jammed_range(t.jammed_range);
  m.aperture_deg(t.aperture_deg);
  m.radius(t.radius);
  m.sides(t.sides);
  m.rotation_deg(t.rotation_deg);
  m.height(t.height);
  m.appear_at(t.appear_at);
  m.disappear_at(t.disappear_at);
  m.active(t.active_at(time));
  m.order(order);
  m.revision(revision);
  m.map_size(map_size);
  return m;
}

ThreatOrError from_msg(const msg::Threat& m) {
  ThreatOrError out;
  const std::string id = m.id().to_string(), kind_name = m.kind().to_string();
  const auto fail = [&](const std::string& what) {
    out.error = "threat '" + id + "': " + what;
    return out;
  };
  if (id.empty()) return fail("empty id");
  const auto kind = model::threat_kind_from_string(kind_name);
  if (!kind) return fail("unknown kind '" + kind_name + "'");
  for (double v : {m.range(), m.jammed_range(), m.aperture_deg(), m.radius(), m.rotation_deg(), m.height(),
                   m.appear_at()})
    if (!std::isfinite(v)) return fail("a parameter is not finite");
  if (!finite(m.position())) return fail("position is not finite");
  if (std::isnan(m.disappear_at()) || !(m.disappear_at() > m.appear_at()))
    return fail("disappear_at must be later than appear_at");
  model::Threat t;
  t.id = id;
  t.kind = *kind;
  t.appear_at = m.appear_at();
  t.disappear_at = m.disappear_at();
  switch (t.kind) {
    case model::ThreatKind::kRadar:
      if (!(m.range() > 0) || m.jammed_range() < 0 || m.jammed_range() > m.range())
        return fail("radar needs range > 0 and 0 <= jammed_range <= range");
      t.position = from_msg(m.position());
      t.range = m.range();
      t.jammed_range = m.jammed_range();
      break;
    case model::ThreatKind::kMissile:
      if (!(m.range() > 0) || !(m.aperture_deg() > 0 && m.aperture_deg() < 90))
        return fail("missile needs range > 0 and aperture_deg in (0, 90)");
      t.position = from_msg(m.position());
      t.range = m.range();
      t.aperture_deg = m.aperture_deg();
      break;
    case model::ThreatKind::kMountain:
      if (!(m.radius() > 0) || m.sides() < 3 || m.sides() > 64 || !(m.height() > 0) || m.height() > 1000)
        return fail("mountain needs radius > 0, sides in [3, 64], height in (0, 1000]");
      t.center = {m.position().x(), m.position().y()};
      t.radius = m.radius();
      t.sides = m.sides();
      t.rotation_deg = m.rotation_deg();
      t.height = m.height();
      break;
  }
  out.threat = t;
  return out;
}

}  // namespace formation::dds
