# Generated from idl/formation.idl (struct formation::msg::LinkEntry) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
int32 neighbour  # UAV id
float64 distance  # [m]
bool usable  # within comm range and not cut
