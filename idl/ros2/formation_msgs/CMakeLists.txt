# A ROS 2 interface package, built by colcon in a ROS 2 workspace (copy or
# link this folder into its src/). Not part of the formation's own build:
# its .msg files are generated from idl/formation.idl by
# idl/ros2/idl-to-msg.cjs, and a test keeps them in step (docs/ros2.md).
cmake_minimum_required(VERSION 3.8)
project(formation_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
file(GLOB _msgs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${_msgs})
ament_export_dependencies(rosidl_default_runtime)
ament_package()
