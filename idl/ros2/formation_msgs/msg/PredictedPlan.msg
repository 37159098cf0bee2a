# Generated from idl/formation.idl (struct formation::msg::PredictedPlan) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
uint64 mission  # the mission's identity: samples of another mission are refused and counted
int32 id  # the DDS key
int32 step
int32 round
int32 epoch
Vec3[<=256] positions  # stages 1..K
bool settled  # the round moved less than the sender's tolerance (planning/round_residual.h)
bool last  # the sender's last round of the step: it stands for every later round
