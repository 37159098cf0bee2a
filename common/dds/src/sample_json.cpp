#include "formation/dds/sample_json.h"

#include <cmath>
#include <string>
#include <vector>

namespace formation::dds {

using nlohmann::json;

namespace {
json u64(unsigned long long v) { return std::to_string(v); }
json i64(long long v) { return std::to_string(v); }
json real(double v) { return std::isnan(v) ? json(nullptr) : json(v); }
template <class T, class F>
json list(const std::vector<T>& items, F each) {
  json out = json::array();
  for (const auto& item : items) out.push_back(each(item));
  return out;
}
json reals(const std::vector<double>& v) { return list(v, real); }

}  // namespace

json to_json(const msg::Vec3& v) { return {{"x", real(v.x())}, {"y", real(v.y())}, {"z", real(v.z())}}; }
json to_json(const msg::LinkEntry& l) {
  return {{"neighbour", l.neighbour()}, {"distance", real(l.distance())}, {"usable", l.usable()}};
}
json to_json(const msg::PlanningTelemetry& p) {
  return {{"state_misses", u64(p.state_misses())},
          {"stale", u64(p.stale())},
          {"holds", u64(p.holds())},
          {"guarded", u64(p.guarded())},
          {"one_sided", u64(p.one_sided())},
          {"refused", u64(p.refused())},
          {"rounds_solved", u64(p.rounds_solved())},
          {"link_fallbacks", u64(p.link_fallbacks())},
          {"elastic_fallbacks", u64(p.elastic_fallbacks())},
          {"split_shortfalls", u64(p.split_shortfalls())},
          {"link_shortfalls", u64(p.link_shortfalls())},
          {"max_split_shortfall_m", real(p.max_split_shortfall_m())},
          {"max_link_shortfall_m", real(p.max_link_shortfall_m())},
          {"plan_s", real(p.plan_s())},
          {"last_solve_ms", real(p.last_solve_ms())},
          {"last_status", p.last_status()},
          {"last_rounds", p.last_rounds()}};
}
json to_json(const msg::UavState& s) {
  return {{"mission", u64(s.mission())},
          {"id", s.id()},
          {"step", s.step()},
          {"round", s.round()},
          {"epoch", s.epoch()},
          {"sim_time", real(s.sim_time())},
          {"position", to_json(s.position())},
          {"heading", real(s.heading())},
          {"speed", real(s.speed())},
          {"omega", real(s.omega())},
          {"vz", real(s.vz())},
          {"role", s.role().to_string()},
          {"alive", s.alive()},
          {"links", list(s.links(), [](const msg::LinkEntry& l) { return to_json(l); })},
          {"recipients", s.recipients().to_string()},
          {"sent", u64(s.sent())},
          {"received", u64(s.received())},
          {"round_received", u64(s.round_received())},
          {"state_received", u64(s.state_received())},
          {"dropped", u64(s.dropped())},
          {"mean_age_s", real(s.mean_age_s())},
          {"planning", to_json(s.planning())},
          {"wait_s", real(s.wait_s())},
          {"publish_s", real(s.publish_s())},
          {"bytes_sent", u64(s.bytes_sent())},
          {"bytes_received", u64(s.bytes_received())},
          {"foreign", u64(s.foreign())},
          {"sent_unix_ns", i64(s.sent_unix_ns())},
          {"station_delay_s", real(s.station_delay_s())}};
}
json to_json(const msg::PredictedPlan& p) {
  return {{"mission", u64(p.mission())},
          {"id", p.id()},
          {"step", p.step()},
          {"round", p.round()},
          {"epoch", p.epoch()},
          {"positions", list(p.positions(), [](const msg::Vec3& v) { return to_json(v); })},
          {"settled", p.settled()},
          {"last", p.last()}};
}
json to_json(const msg::CouplingPrice& c) {
  return {{"other", c.other()}, {"kind", c.kind()}, {"price", reals(c.price())}, {"share", reals(c.share())}};
}
json to_json(const msg::DualPrices& d) {
  return {{"mission", u64(d.mission())},
          {"id", d.id()},
          {"step", d.step()},
          {"round", d.round()},
          {"epoch", d.epoch()},
          {"couplings", list(d.couplings(), [](const msg::CouplingPrice& c) { return to_json(c); })}};
}
json to_json(const msg::RoundData& r) {
  return {{"mission", u64(r.mission())},
          {"id", r.id()},
          {"recipients", r.recipients().to_string()},
          {"plan", to_json(r.plan())},
          {"prices", to_json(r.prices())}};
}
json to_json(const msg::Threat& t) {
  return {{"mission", u64(t.mission())},
          {"id", t.id().to_string()},
          {"kind", t.kind().to_string()},
          {"position", to_json(t.position())},
          {"range", real(t.range())},
          {"jammed_range", real(t.jammed_range())},
          {"aperture_deg", real(t.aperture_deg())},
          {"radius", real(t.radius())},
          {"sides", t.sides()},
          {"rotation_deg", real(t.rotation_deg())},
          {"height", real(t.height())},
          {"appear_at", real(t.appear_at())},
          {"disappear_at", real(t.disappear_at())},
          {"active", t.active()},
          {"order", t.order()},
          {"revision", t.revision()},
          {"map_size", t.map_size()}};
}
json to_json(const msg::Command& c) {
  return {{"mission", u64(c.mission())},
          {"seq", c.seq()},
          {"kind", c.kind().to_string()},
          {"step", c.step()},
          {"uavs", c.uavs()},
          {"threat_revision", c.threat_revision()},
          {"epoch_ns", i64(c.epoch_ns())},
          {"assignment_epoch", c.assignment_epoch()},
          {"members", c.members()},
          {"value", real(c.value())},
          {"sent_unix_ns", i64(c.sent_unix_ns())}};
}
json to_json(const msg::ConnectivityReport& c) {
  return {{"mission", u64(c.mission())},
          {"step", c.step()},
          {"sim_time", real(c.sim_time())},
          {"edges", list(c.edges(), [](const msg::Edge& e) { return json{{"a", e.a()}, {"b", e.b()}}; })},
          {"links", c.links()},
          {"components", c.components()},
          {"lambda2", real(c.lambda2())},
          {"link_breaks", c.link_breaks()}};
}

}  // namespace formation::dds
