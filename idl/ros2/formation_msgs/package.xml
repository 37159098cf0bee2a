<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>formation_msgs</name>
  <version>0.1.0</version>
  <description>The messages of the UAV formation (idl/formation.idl) as ROS 2 interfaces: run the mission with --ros2-names and ros2 topic echo, rosbag2 and Foxglove read its topics (docs/ros2.md).</description>
  <maintainer email="maintainers@uav-formation.invalid">uav-formation maintainers</maintainer>
  <license>unspecified (the project declares no license yet)</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
