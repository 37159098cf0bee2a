# Generated from idl/formation.idl (struct formation::msg::CouplingPrice) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
# One coupling constraint with a neighbour: kind 0 collision, 1 link range
# (planning::CouplingKind; any other kind is refused).
int32 other
byte kind
float64[<=256] price  # multiplier per stage [cost per metre]
float64[<=256] share  # this UAV's share σ per stage
