#include "formation/dds/conversions.h"

#include "formation/model/wire_bounds.h"

#include <cmath>

#include "formation/model/limits.h"
#include "formation/planning/round_residual.h"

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
  if (t.kind == model::ThreatKind::kMountain) m.position(to_msg(Eigen::Vector3d(t.center.x(), t.center.y(), 0.0)));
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
  // Its place in the map: slot `order` of a map of `map_size` threats.
  if (m.map_size() < 1 || static_cast<std::size_t>(m.map_size()) > model::wire::kThreats || m.order() < 0 ||
      m.order() >= m.map_size() || m.revision() < 0) {
    out.error = "threat '" + id + "': slot " + std::to_string(m.order()) + " of a map of " +
                std::to_string(m.map_size()) + " threats (revision " + std::to_string(m.revision()) +
                ") is not a place in a threat map of at most " + std::to_string(model::wire::kThreats);
    return out;
  }
  const auto kind = model::threat_kind_from_string(kind_name);
  if (!kind) {
    out.error = "threat '" + id + "': type: unknown threat type '" + kind_name + "' (radar, missile, mountain)";
    return out;
  }
  model::Threat t;
  t.id = id;
  t.kind = *kind;
  t.appear_at = m.appear_at();
  t.disappear_at = m.disappear_at();
  if (t.kind == model::ThreatKind::kMountain) {
    t.center = {m.position().x(), m.position().y()};
    t.radius = m.radius();
    t.sides = m.sides();
    t.rotation_deg = m.rotation_deg();
    t.height = m.height();
  } else {
    t.position = from_msg(m.position());
    t.range = m.range();
    if (t.kind == model::ThreatKind::kRadar) t.jammed_range = m.jammed_range();
    else t.aperture_deg = m.aperture_deg();
  }
  // The scenario parser's rules, the same function (model/limits.h): a
  // threat the station could publish is never refused here, or the agents
  // would wait for a threat-map revision that never completes.
  if (const auto refusal = model::limits::check_threat(t)) {
    out.error = "threat '" + id + "': " + refusal->field + ": " + refusal->what;
    return out;
  }
  out.threat = t;
  return out;
}

}  // namespace formation::dds

namespace formation::dds {

msg::UavState to_msg(const planning::StateMessage& s) {
  msg::UavState m;
  m.id(s.id);
  m.step(s.step);
  m.round(s.round);
  m.epoch(s.epoch);
  m.position(to_msg(s.position));
  m.heading(s.heading);
  m.speed(s.speed);
  m.alive(s.alive);
  return m;
}

planning::StateMessage from_msg(const msg::UavState& m) {
  planning::StateMessage s;
  s.id = m.id();
  s.step = m.step();
  s.round = m.round();
  s.epoch = m.epoch();
  s.position = from_msg(m.position());
  s.heading = m.heading();
  s.speed = m.speed();
  s.alive = m.alive();
  return s;
}

msg::ConnectivityReport to_msg(int step, double t, const model::ConnectivitySample& sample) {
  msg::ConnectivityReport c;
  c.step(step);
  c.sim_time(t);
  for (const auto& [a, b] : sample.links) {
    if (c.edges().size() == model::wire::kEdges) break;
    msg::Edge e;
    e.a(a);
    e.b(b);
    c.edges().push_back(e);
  }
  c.links(static_cast<int32_t>(sample.links.size()));
  c.components(sample.components);
  c.lambda2(sample.lambda2);
  c.link_breaks(sample.link_breaks);
  return c;
}

msg::PlanningTelemetry to_msg(const planning::Telemetry& t) {
  msg::PlanningTelemetry m;
  m.state_misses(t.state_misses);
  m.stale(t.stale);
  m.holds(t.holds);
  m.guarded(t.guarded);
  m.one_sided(t.one_sided);
  m.refused(t.refused);
  m.rounds_solved(t.rounds_solved);
  m.link_fallbacks(t.link_fallbacks);
  m.elastic_fallbacks(t.elastic_fallbacks);
  m.split_shortfalls(t.split_shortfalls);
  m.link_shortfalls(t.link_shortfalls);
  m.max_split_shortfall_m(t.max_split_shortfall_m);
  m.max_link_shortfall_m(t.max_link_shortfall_m);
  m.plan_s(t.plan_s);
  m.last_solve_ms(t.last_solve_ms);
  m.last_status(t.last_status);
  m.last_rounds(t.last_rounds);
  return m;
}

planning::Telemetry from_msg(const msg::PlanningTelemetry& m) {
  planning::Telemetry t;
  t.state_misses = m.state_misses();
  t.stale = m.stale();
  t.holds = m.holds();
  t.guarded = m.guarded();
  t.one_sided = m.one_sided();
  t.refused = m.refused();
  t.rounds_solved = m.rounds_solved();
  t.link_fallbacks = m.link_fallbacks();
  t.elastic_fallbacks = m.elastic_fallbacks();
  t.split_shortfalls = m.split_shortfalls();
  t.link_shortfalls = m.link_shortfalls();
  t.max_split_shortfall_m = m.max_split_shortfall_m();
  t.max_link_shortfall_m = m.max_link_shortfall_m();
  t.plan_s = m.plan_s();
  t.last_solve_ms = m.last_solve_ms();
  t.last_status = m.last_status();
  t.last_rounds = m.last_rounds();
  return t;
}

std::string check_uav_state(const msg::UavState& m, int sender) {
  if (auto e = planning::check_state(from_msg(m), sender); !e.empty()) return e;
  const std::string who = "state of UAV " + std::to_string(sender);
  if (!std::isfinite(m.omega()) || !std::isfinite(m.vz()) || !std::isfinite(m.sim_time()))
    return who + ": applied control is not finite";
  const planning::Telemetry t = from_msg(m.planning());
  std::string bad;
  planning::for_each_figure([&](const char* name, auto field, planning::Combine) {
    const double v = static_cast<double>(t.*field);
    if (bad.empty() && !(std::isfinite(v) && v >= 0)) bad = name;
  });
  if (bad.empty() && !(std::isfinite(t.last_solve_ms) && t.last_solve_ms >= 0)) bad = "last_solve_ms";
  if (!bad.empty()) return who + ": telemetry " + bad + " is not a finite figure >= 0";
  if (!planning::solve_outcome_from_wire(t.last_status))
    return who + ": telemetry last_status " + std::to_string(t.last_status) + " is not a solve outcome";
  if (t.last_rounds < 0 || t.last_rounds > planning::kMaxRounds)
    return who + ": telemetry last_rounds " + std::to_string(t.last_rounds) + " is not a round count (0.." +
           std::to_string(planning::kMaxRounds) + ")";
  return {};
}

msg::PredictedPlan to_msg(const planning::PlanMessage& p) {
  msg::PredictedPlan m;
  m.id(p.id);
  m.step(p.step);
  m.round(p.round);
  m.epoch(p.epoch);
  for (const auto& v : p.positions) m.positions().push_back(to_msg(v));
  m.settled(p.settled);
  m.last(p.last);
  return m;
}

planning::PlanMessage from_msg(const msg::PredictedPlan& m) {
  planning::PlanMessage p;
  p.id = m.id();
  p.step = m.step();
  p.round = m.round();
  p.settled = m.settled();
  p.last = m.last();
  p.epoch = m.epoch();
  for (const auto& v : m.positions()) p.positions.push_back(from_msg(v));
  return p;
}

msg::DualPrices to_msg(const planning::PriceMessage& p) {
  msg::DualPrices m;
  m.id(p.id);
  m.step(p.step);
  m.round(p.round);
  m.epoch(p.epoch);
  for (const auto& c : p.couplings) {
    msg::CouplingPrice w;
    w.other(c.other);
    w.kind(static_cast<uint8_t>(c.kind));
    w.price(c.price);
    w.share(c.share);
    m.couplings().push_back(w);
  }
  return m;
}

msg::RoundData round_sample(const planning::PlanMessage& plan, const planning::PriceMessage& prices,
                            const std::string& recipients) {
  msg::RoundData m;
  m.id(plan.id);
  m.recipients(recipients);
  m.plan(to_msg(plan));
  m.prices(to_msg(prices));
  return m;
}

std::string check_round(const msg::RoundData& m, int sender, int horizon) {
  const std::string of = "round sample of UAV " + std::to_string(sender);
  const msg::PredictedPlan& plan = m.plan();
  const msg::DualPrices& prices = m.prices();
  if (m.id() != sender || plan.id() != sender || prices.id() != sender)
    return of + ": names UAV " + std::to_string(m.id()) + " (plan " + std::to_string(plan.id()) + ", prices " +
           std::to_string(prices.id()) + ")";
  if (plan.step() != prices.step() || plan.round() != prices.round())
    return of + ": its plan (step " + std::to_string(plan.step()) + " round " + std::to_string(plan.round()) +
           ") and prices (step " + std::to_string(prices.step()) + " round " + std::to_string(prices.round()) +
           ") are of different rounds";
  if (auto e = planning::check_plan(from_msg(plan), sender, horizon); !e.empty()) return e;
  const PricesOrError p = from_msg(prices);
  if (!p.prices) return p.error;
  return planning::check_prices(*p.prices, sender, horizon);
}

PricesOrError from_msg(const msg::DualPrices& m) {
  PricesOrError out;
  planning::PriceMessage p;
  p.id = m.id();
  p.step = m.step();
  p.round = m.round();
  p.epoch = m.epoch();
  for (const auto& w : m.couplings()) {
    const auto kind = planning::coupling_kind_from_wire(w.kind());
    if (!kind) {
      out.error = "prices of UAV " + std::to_string(m.id()) + ": unknown coupling kind " + std::to_string(w.kind());
      return out;
    }
    p.couplings.push_back({w.other(), *kind, w.price(), w.share()});
  }
  out.prices = std::move(p);
  return out;
}

const char* to_wire(CommandKind kind) {
  switch (kind) {
    case CommandKind::kStep: return "step";
    case CommandKind::kStop: return "stop";
    case CommandKind::kStart: return "start";
    case CommandKind::kKill: return "kill";
    case CommandKind::kCut: return "cut";
    case CommandKind::kRestore: return "restore";
    case CommandKind::kLoss: return "loss";
    case CommandKind::kAssign: return "assign";
    case CommandKind::kReplay: return "replay";
  }
  return "?";
}

std::optional<CommandKind> command_kind_from_wire(const std::string& text) {
  for (CommandKind k : {CommandKind::kStep, CommandKind::kStop, CommandKind::kStart, CommandKind::kKill,
                        CommandKind::kCut, CommandKind::kRestore, CommandKind::kLoss, CommandKind::kAssign, CommandKind::kReplay})
    if (text == to_wire(k)) return k;
  return std::nullopt;
}

std::string check_command(const msg::Command& c) {
  const std::string kind = c.kind().to_string();
  const auto k = command_kind_from_wire(kind);
  if (!k) return "command " + std::to_string(c.seq()) + ": unknown kind '" + kind + "'";
  const std::string what = "command " + std::to_string(c.seq()) + " (" + kind + ")";
  if (*k == CommandKind::kLoss) {
    if (c.uavs().size() != 0 && c.uavs().size() != 2) return what + ": needs no UAV id (every link) or two";
    if (!(c.value() >= 0.0 && c.value() <= 1.0)) return what + ": loss probability outside [0, 1]";
  } else {
    const size_t need = *k == CommandKind::kKill ? 1 : (*k == CommandKind::kCut || *k == CommandKind::kRestore) ? 2 : 0;
    if (c.uavs().size() != need) return what + ": needs " + std::to_string(need) + " UAV ids";
  }
  if (c.uavs().size() == 2 && c.uavs()[0] == c.uavs()[1]) return what + ": a link needs two different UAVs";
  if ((*k == CommandKind::kStep || *k == CommandKind::kReplay) && c.step() < 0) return what + ": step before 0";
  if (c.assignment_epoch() < 0) return what + ": negative assignment epoch";
  if (*k == CommandKind::kAssign) {
    if (c.step() < 0) return what + ": step before 0";
    for (size_t i = 1; i < c.members().size(); ++i)
      if (c.members()[i] <= c.members()[i - 1]) return what + ": members not strictly ascending";
  }
  return {};
}

}  // namespace formation::dds
