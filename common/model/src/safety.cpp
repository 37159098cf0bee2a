#include "formation/model/safety.h"

#include <sstream>


namespace formation::model {

namespace {
std::string fixed(double v, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}
}  // namespace

SafetyVerdict judge_safety(const SafetyFigures& r) {
  SafetyVerdict v;
  if (r.collisions > 0)
    v.violations.push_back({"min_separation_m", r.min_separation_m, r.d_min, r.collisions,
                            "separation " + fixed(r.min_separation_m, 1) + " m below d_min " + fixed(r.d_min, 1) +
                                " m (" + std::to_string(r.collisions) + " pair-steps)"});
  if (r.terrain_incursions > 0)
    v.violations.push_back({"terrain_clearance_min_m", r.terrain_clearance_min_m, 0.0, r.terrain_incursions,
                            "inside terrain: clearance " + fixed(r.terrain_clearance_min_m, 1) + " m below 0 m (" +
                                std::to_string(r.terrain_incursions) + " UAV-steps)"});
  if (r.disconnected_steps > 0)
    v.violations.push_back({"connected_fraction", r.connected_fraction, 1.0, r.disconnected_steps,
                            "backbone disconnected at " + std::to_string(r.disconnected_steps) +
                                " steps (connected " + fixed(r.connected_fraction, 3) + " of steps)"});
  if (r.solver_failures > 0)
    v.violations.push_back({"solver.failures", static_cast<double>(r.solver_failures), 0.0, r.solver_failures,
                            std::to_string(r.solver_failures) + " solves failed (their plans not used)"});
  v.ok = v.violations.empty();
  v.clearance_margin_shortfalls = r.clearance_margin_shortfalls;
  return v;
}

nlohmann::json SafetyVerdict::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& x : violations)
    list.push_back({{"figure", x.figure}, {"value", x.value}, {"limit", x.limit}, {"count", x.count}, {"what", x.what}});
  return {{"ok", ok}, {"violations", list}, {"clearance_margin_shortfalls", clearance_margin_shortfalls}};
}

std::string SafetyVerdict::summary() const {
  if (ok) return "safety ok";
  std::string out = "SAFETY VIOLATED: ";
  for (size_t i = 0; i < violations.size(); ++i) out += (i ? "; " : "") + violations[i].what;
  return out;
}

}  // namespace formation::model
