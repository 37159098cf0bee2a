# Generated from idl/formation.idl (struct formation::msg::DualPrices) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
uint64 mission  # the mission's identity: samples of another mission are refused and counted
int32 id  # the DDS key
int32 step
int32 round
int32 epoch
CouplingPrice[<=256] couplings
