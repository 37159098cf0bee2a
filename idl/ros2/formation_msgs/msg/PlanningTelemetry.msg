# Generated from idl/formation.idl (struct formation::msg::PlanningTelemetry) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
# One UAV's planning figures over the mission so far (planning::Telemetry,
# planning/telemetry.h: the meaning of each), carried in its report.
uint64 state_misses  # heard states older than the step's round 0
uint64 stale  # neighbour-rounds planned on an older plan or prices
uint64 holds  # rounds that kept the previous plan
uint64 guarded  # neighbour-rounds guarded for missing data
uint64 one_sided  # coupling entries only the sender held
uint64 refused  # inputs the planner refused as inconsistent
uint64 rounds_solved
uint64 link_fallbacks  # rounds flown on a plan with the link rows elastic
uint64 elastic_fallbacks  # ... with the collision rows elastic too
uint64 split_shortfalls  # rounds whose plan missed a collision split row
uint64 link_shortfalls  # rounds whose plan missed a link split row
float64 max_split_shortfall_m  # by how much at most [m]
float64 max_link_shortfall_m
float64 plan_s  # wall time in the planner's rounds [s]
float64 last_solve_ms  # the last round's solve
int32 last_status  # planning::SolveOutcome: 0 converged, 1 stopped short (plan flown), 2 failed (previous plan kept)
int32 last_rounds  # exchange rounds planned in the step this report ends (0..planning::kMaxRounds)
