# Generated from idl/formation.idl (struct formation::msg::RoundData) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
# One round of a UAV's exchange with one neighbour (neighbour-only
# delivery, topic "uav<from>/round/uav<to>"): its plan and the prices of its
# couplings with that neighbour, in one sample. The inner samples carry the
# same id, step and round as this one (checked on arrival).
uint64 mission  # the mission's identity: samples of another mission are refused and counted
int32 id  # the DDS key
PredictedPlan plan
DualPrices prices
