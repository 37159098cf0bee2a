# Generated from idl/formation.idl (struct formation::msg::Edge) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
int32 a
int32 b
