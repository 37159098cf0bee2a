# Generated from idl/formation.idl (struct formation::msg::UavState) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
# Round 0 of a step: the state at the step's start. Round -1: the report
# after the step, with the control that was applied over it.
uint64 mission  # the mission's identity: samples of another mission are refused and counted
int32 id  # the DDS key
int32 step
int32 round
int32 epoch  # the assignment epoch it flies (planning/assignment.h)
float64 sim_time
Vec3 position
float64 heading  # ψ [rad]
float64 speed  # v [m/s]
float64 omega  # [rad/s]
float64 vz  # [m/s]
string<=32 role
bool alive
LinkEntry[<=256] links
# Whom this state is for (planning/state_scope.h): ",3,7," or "*" for
# everyone; each agent's reader takes only what names it (Node::reader's
# content filter, applied on arrival). The ground station reads all.
string<=2048 recipients
# Messaging counters for the ground station's results.
uint64 sent
uint64 received
uint64 round_received  # of them, round samples (plan and prices, addressed to this UAV)
uint64 state_received  # of them, states of the mission's steps (hellos not counted)
uint64 dropped
float64 mean_age_s
PlanningTelemetry planning  # its planner's figures so far, and its last round's solve
# Cumulative wall time of this agent's steps [s] waiting and writing (its
# planning time is planning.plan_s), and the CDR payload bytes it wrote
# (RTPS headers and acks not counted).
float64 wait_s
float64 publish_s
uint64 bytes_sent
uint64 bytes_received  # the CDR payload of the samples it took
uint64 foreign  # samples of another mission this agent refused
# Clocks (docs/deployment.md): the agent's system clock when it wrote
# this sample [ns since 1970], and the smallest (its clock at receipt −
# the station's at sending) over the station's commands so far [s]: its
# clock offset plus the one-way delay (NaN before any command).
int64 sent_unix_ns
float64 station_delay_s
