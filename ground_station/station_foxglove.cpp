// The Foxglove bridge's feed (foxglove_bridge.h): the channels of the
// recording (docs/recording.md) that the station holds as it flies, one
// message per step on each, and the threats and events when they change.
#include <spdlog/spdlog.h>

#include <cmath>

#include "foxglove_assets.h"
#include "formation/model/step_figures.h"
#include "formation/report/report.h"
#include "station.h"

namespace formation::ground_station {

namespace {

using nlohmann::json;

constexpr const char* kFrame = "scenario";  // x east, y north, z up [m]
// One colour per UAV, in the scenario's order (the recording's).
constexpr const char* kUavColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                       "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

json colour(const std::string& hex, double a) {
  const long n = std::strtol(hex.c_str() + 1, nullptr, 16);
  return {{"r", ((n >> 16) & 255) / 255.0}, {"g", ((n >> 8) & 255) / 255.0}, {"b", (n & 255) / 255.0}, {"a", a}};
}
json stamp(double t) {
  const auto ns = static_cast<long long>(std::llround(t * 1e9));
  return {{"sec", ns / 1000000000LL}, {"nsec", ns % 1000000000LL}};
}
json pose(double x, double y, double z, double psi = 0) {
  return {{"position", {{"x", x}, {"y", y}, {"z", z}}},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(psi / 2)}, {"w", std::cos(psi / 2)}}}};
}
json entity(double t, const std::string& id) {
  json e = {{"timestamp", stamp(t)}, {"frame_id", kFrame}, {"id", id}, {"lifetime", stamp(0)}, {"frame_locked", false},
            {"metadata", json::array()}};
  for (const char* k : {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[k] = json::array();
  return e;
}
json text(double x, double y, double z, const std::string& label, const json& c) {
  return {{"pose", pose(x, y, z)}, {"billboard", true}, {"font_size", 14.0}, {"scale_invariant", true},
          {"color", c},           {"text", label}};
}
// A scene that replaces the topic's previous one whole.
json scene(double t, json entities) {
  return {{"deletions", json::array({{{"timestamp", stamp(t)}, {"type", 1}, {"id", ""}}})},
          {"entities", std::move(entities)}};
}

// The threats active at t: domes of their range, mountains as prisms.
json threat_scene(double t, const model::Scenario& s) {
  json entities = json::array();
  for (const auto& th : s.threats) {
    if (!th.active_at(t)) continue;
    json e = entity(t, th.id);
    if (th.kind == model::ThreatKind::kMountain) {
      const json m = report::map_threat(th);
      json points = json::array();
      const auto& ring = m["polygon"];
      const auto p = [](double x, double y, double z) { return json{{"x", x}, {"y", y}, {"z", z}}; };
      for (size_t k = 0; k < ring.size(); ++k) {
        const double ax = ring[k][0], ay = ring[k][1], bx = ring[(k + 1) % ring.size()][0],
                     by = ring[(k + 1) % ring.size()][1];
        for (const json& q : {p(th.center.x(), th.center.y(), th.height), p(ax, ay, th.height), p(bx, by, th.height),
                              p(ax, ay, 0), p(bx, by, 0), p(bx, by, th.height), p(ax, ay, 0), p(bx, by, th.height),
                              p(ax, ay, th.height)})
          points.push_back(q);
      }
      e["triangles"].push_back({{"pose", pose(0, 0, 0)}, {"points", points}, {"color", colour("#8c6d46", 0.85)},
                                {"colors", json::array()}, {"indices", json::array()}});
      e["texts"].push_back(text(th.center.x(), th.center.y(), th.height + 50, th.id, colour("#5a4630", 1)));
    } else {
      const auto dome = [&](double r, double a) {
        return json{{"pose", pose(th.position.x(), th.position.y(), th.position.z())},
                    {"size", {{"x", 2 * r}, {"y", 2 * r}, {"z", 2 * r}}},
                    {"color", colour(th.kind == model::ThreatKind::kRadar ? "#d62728" : "#800000", a)}};
      };
      e["spheres"].push_back(dome(th.range, 0.10));
      if (th.kind == model::ThreatKind::kRadar && th.jammed_range > 0) e["spheres"].push_back(dome(th.jammed_range, 0.18));
      e["texts"].push_back(text(th.position.x(), th.position.y(), th.position.z() + 100, th.id, colour("#800000", 1)));
    }
    entities.push_back(std::move(e));
  }
  return scene(t, std::move(entities));
}

}  // namespace

void GroundStation::start_foxglove() {
  if (!opt_.foxglove) return;
  FoxgloveOptions o = opt_.foxglove_options;
  o.host = opt_.dashboard_options.host;
  // The dashboard's secret; a station without a dashboard makes its own.
  o.token = dashboard_ ? dashboard_->token() : (opt_.dashboard_options.open ? "" : random_token());
  if (!opt_.dashboard_options.token.empty()) o.token = opt_.dashboard_options.token;
  foxglove_ = std::make_unique<FoxgloveBridge>(o, "uav-formation ground station, mission " +
                                                      formation::dds::to_hex(opt_.mission));
  const json schemas = json::parse(assets::kFoxgloveSchemas);
  const auto channel = [&](const std::string& topic, const std::string& schema) {
    return foxglove_->add_channel(topic, schema, schemas.at(schema).dump());
  };
  for (const auto& u : timeline_.initial().uavs) foxglove_channels_.pose[u.id] = channel("/uav" + std::to_string(u.id) + "/pose", "foxglove.PoseInFrame");
  foxglove_channels_.formation = channel("/formation", "foxglove.SceneUpdate");
  foxglove_channels_.links = channel("/links", "foxglove.SceneUpdate");
  foxglove_channels_.threats = channel("/threats", "foxglove.SceneUpdate");
  foxglove_channels_.events = channel("/events", "foxglove.Log");
  const std::string address = foxglove_->url() + (o.token.empty() ? "" : "?token=" + o.token);
  if (opt_.dashboard_options.token.empty()) spdlog::info("Foxglove WebSocket {}", address);
  else spdlog::info("Foxglove WebSocket {} (with the token given with --dashboard-token)", foxglove_->url());
}

void GroundStation::publish_foxglove(double t) {
  if (!foxglove_) return;
  const auto ns = static_cast<std::uint64_t>(std::llround(std::max(0.0, t) * 1e9));
  const model::Scenario& s = timeline_.current();
  std::map<int, size_t> index;  // UAV id -> its place in the scenario (its colour)
  for (const auto& u : timeline_.initial().uavs) index.emplace(u.id, index.size());
  json markers = json::array();
  for (const auto& r : step_rows_) {
    const auto ch = foxglove_channels_.pose.find(r.id);
    if (ch == foxglove_channels_.pose.end()) continue;
    foxglove_->publish(ch->second, ns,
                       json({{"timestamp", stamp(t)}, {"frame_id", kFrame}, {"pose", pose(r.p.x(), r.p.y(), r.p.z(), r.psi)}})
                           .dump());
    const std::string c = kUavColours[index[r.id] % std::size(kUavColours)];
    json e = entity(t, "uav" + std::to_string(r.id));
    e["spheres"].push_back({{"pose", pose(r.p.x(), r.p.y(), r.p.z())}, {"size", {{"x", 60}, {"y", 60}, {"z", 60}}},
                            {"color", colour(c, r.alive ? 1.0 : 0.3)}});
    e["texts"].push_back(text(r.p.x(), r.p.y(), r.p.z() + 80, std::to_string(r.id), colour(c, 1.0)));
    markers.push_back(std::move(e));
  }
  foxglove_->publish(foxglove_channels_.formation, ns, scene(t, std::move(markers)).dump());
  // The links in range, coloured by state: cut red, stretched beyond the
  // link limit orange, else green.
  json lines = json::array();
  for (const StepLink& l : step_links()) {
    const auto &ra = step_rows_[l.a], &rb = step_rows_[l.b];
    const std::string state = l.state;
    lines.push_back({{"type", 2}, {"pose", pose(0, 0, 0)}, {"thickness", 2.0}, {"scale_invariant", true},
                     {"points", {{{"x", ra.p.x()}, {"y", ra.p.y()}, {"z", ra.p.z()}},
                                 {{"x", rb.p.x()}, {"y", rb.p.y()}, {"z", rb.p.z()}}}},
                     {"color", colour(state == "cut" ? "#d62728" : state == "stretched" ? "#ff7f0e" : "#2ca02c", 0.8)},
                     {"colors", json::array()}, {"indices", json::array()}});
  }
  json links = entity(t, "links");
  links["lines"] = std::move(lines);
  foxglove_->publish(foxglove_channels_.links, ns, scene(t, json::array({links})).dump());
  // The threats, when what is active changed.
  std::string active;
  for (const auto& th : s.threats)
    if (th.active_at(t)) active += report::map_threat(th).dump();
  if (active != foxglove_threats_ || t == 0) {
    foxglove_threats_ = active;
    foxglove_->publish(foxglove_channels_.threats, ns, threat_scene(t, s).dump());
  }
  for (; foxglove_events_sent_ < events_.size(); ++foxglove_events_sent_) {
    const auto& e = events_[foxglove_events_sent_];
    const bool refused = e.outcome.rfind("refused", 0) == 0;
    foxglove_->publish(foxglove_channels_.events, static_cast<std::uint64_t>(std::llround(std::max(0.0, e.t) * 1e9)),
                       json({{"timestamp", stamp(e.t)}, {"level", refused ? 3 : 2}, {"message", e.command + ": " + e.outcome},
                             {"name", e.source}, {"file", "events.csv"}, {"line", foxglove_events_sent_ + 2}})
                           .dump());
  }
}

}  // namespace formation::ground_station
