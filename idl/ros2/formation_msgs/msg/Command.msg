# Generated from idl/formation.idl (struct formation::msg::Command) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
# kind: "step" (advance to `step`), "stop", "start" (real time: step 0
# begins at epoch_ns of the system clock), "kill" (uavs[0] is lost from
# `step` on), "cut" / "restore" (the link uavs[0]–uavs[1] from `step` on),
# "loss" (the link uavs[0]–uavs[1], or every link when uavs is empty, loses
# each sample with probability `value` from `step` on), "assign" (from
# `step` on the formation is assignment epoch `assignment_epoch` of
# `members`: every agent computes the same slots and targets from it),
# "replay" (a resumed ground station: every agent sends again the reports
# it holds of steps `step` .. `step` + 31, dds/conversions.h kReplayWindow).
uint64 mission  # the mission's identity: samples of another mission are refused and counted
int32 seq  # unkeyed: one instance, the history is the command log
string<=16 kind
int32 step
int32[<=8] uavs
int32 threat_revision  # "step": the threat map revision agents must hold first
int64 epoch_ns  # "start"
int32 assignment_epoch  # "assign"; "step": the epoch agents must hold first
int32[<=256] members  # "assign"
float64 value  # "loss"
int64 sent_unix_ns  # the station's system clock when it wrote the command
