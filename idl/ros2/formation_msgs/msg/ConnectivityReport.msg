# Generated from idl/formation.idl (struct formation::msg::ConnectivityReport) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
uint64 mission  # the mission's identity: samples of another mission are refused and counted
int32 step
float64 sim_time
Edge[<=4096] edges  # the first 4096 links in range (UAV ids, a < b)
int32 links  # all links in range: more than edges holds when the formation has more
int32 components
float64 lambda2
int32 link_breaks
