# Generated from idl/formation.idl (struct formation::msg::Vec3) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
float64 x
float64 y
float64 z
