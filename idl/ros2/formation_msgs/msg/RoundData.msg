# Generated from idl/formation.idl (struct formation::msg::RoundData) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
# One round of a UAV: its plan and the prices of all its couplings, in one
# sample on the round stream "uav/round", for the UAVs it names
# (neighbour-only delivery: each agent's reader takes only what names it,
# filtered on arrival; the recipients come right after the key so that the
# filter reads no further). The inner samples carry the same id, step
# and round as this one (checked on arrival).
uint64 mission  # the mission's identity: samples of another mission are refused and counted
int32 id  # the DDS key
string<=2048 recipients  # ",3,7,": the UAVs this round is for
PredictedPlan plan
DualPrices prices
