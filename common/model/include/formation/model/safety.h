#pragma once
// The run's safety verdict: which safety figure was violated, by how much,
// from the figures of a run alone (metrics.h fills them in from
// trajectory.csv, so the verdict is recomputed from it). A
// run that violates any is never reported as a plain success: the summary
// line says so, results.json carries `safety: {ok: false, violations}`, and
// the programs exit with kExitSafetyViolated. Definitions: docs/model.md,
// "Safety verdict".

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace formation::model {

// A mission that was flown to its end but broke a safety figure. (0: all
// held; 1: a run-time error; 2: bad input.)
constexpr int kExitSafetyViolated = 3;

struct SafetyViolation {
  std::string figure;  // the results.json key it is judged on
  double value = 0;    // the worst value flown
  double limit = 0;    // the bound it broke
  int count = 0;       // pair-steps, UAV-steps or steps it was broken at
  std::string what;    // one line for people
};

struct SafetyVerdict {
  bool ok = true;
  std::vector<SafetyViolation> violations;
  // Flown closer to terrain than the planning margin (safety.terrain_clearance)
  // but above it: reported, not a violation (the margin is the planner's
  // smooth constraint, docs/model.md).
  int clearance_margin_shortfalls = 0;

  nlohmann::json to_json() const;
  // "safety ok" or "SAFETY VIOLATED: ...; ..." for the summary line.
  std::string summary() const;
};

// The figures a verdict is judged on (results.json's keys in the comments).
struct SafetyFigures {
  double d_min = 0;                    // the scenario's safety.d_min [m]
  double min_separation_m = 0;         // min_separation_m
  int collisions = 0;                  // pair-steps closer than d_min
  double terrain_clearance_min_m = 0;  // terrain_clearance_min_m
  int terrain_incursions = 0;          // UAV-steps inside terrain
  double connected_fraction = 1;       // connected_fraction
  int disconnected_steps = 0;          // steps with a disconnected backbone
  int solver_failures = 0;             // solver.failures: plans not used
  int clearance_margin_shortfalls = 0;
};

// Judged on: separation below d_min (any pair-step), terrain clearance
// below zero (inside terrain), a disconnected backbone at any step, and
// any solve whose plan could not be used.
SafetyVerdict judge_safety(const SafetyFigures& figures);

}  // namespace formation::model
