#pragma once
// What one UAV's round is about and what it reports: its couplings with its
// neighbours, the neighbours' messages it reads, and the round's report.

#include <string>
#include <vector>

#include "formation/planning/coupling_key.h"
#include "formation/planning/messages.h"
#include "formation/planning/round_residual.h"
#include "formation/planning/solve_outcome.h"
#include "formation/solver/result.h"

namespace formation::planning {


// A neighbour's messages of the round asked for: the newest the transport
// has at or before it (null when it has none). Borrowed for the call.
struct NeighbourRound {
  const PlanMessage* plan = nullptr;
  const PriceMessage* prices = nullptr;
};

struct RoundReport {
  // Coupled neighbours whose round r − 1 plan or prices were missing: their
  // pair rows were guarded stage by stage instead of split (coupling.h).
  int guarded = 0;
  bool held = false;   // guarded, and no attempt solved: the round r − 1 plan was kept
  bool solved = false;
  bool usable = false; // the solve's plan was taken (else the previous plan was kept)
  solver::SolverStatus status = solver::SolverStatus::kSolved;
  SolveOutcome outcome = SolveOutcome::kConverged;  // of the last attempt (kConverged when not solved)
  // The rung of the fallback ladder the plan came from (round_problem.h):
  // 0 the warm-started solve; 1 retried cold; 2 with the link rows elastic
  // (collision rows hard: safety before connectivity); 3 with the
  // collision rows elastic too.
  int fallback = 0;
  // Fallbacks 2 and 3: the largest amount by which the plan misses one of
  // its collision split rows, or one of its link split rows [m] (0: met).
  double split_shortfall_m = 0;
  double link_shortfall_m = 0;
  int iterations = 0;   // over every attempt
  double solve_ms = 0;  // over every attempt
  int stale = 0;       // neighbours whose newest data was older than round r − 1
  // Couplings a neighbour's prices name that this UAV does not hold: under
  // message loss one side may couple a pair from an older state (begin_step)
  // and the other not. Ignored, not refused: the side without the coupling
  // decided from an exact state that the pair cannot meet within the horizon.
  int one_sided = 0;
  // How far this round moved the plan, shares and prices from round r − 1,
  // and whether it settled: within the tolerance, no neighbour guarded, a
  // plan that met its rows (round_residual.h).
  RoundResidual residual;
  bool settled = false;
  int refused = 0;     // inputs refused as inconsistent (never used)
  std::vector<std::string> refusals;  // their reasons
};

}  // namespace formation::planning
