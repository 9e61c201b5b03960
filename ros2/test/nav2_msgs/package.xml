<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>nav2_msgs</name>
  <version>0.0.1</version>
  <description>Test-only stand-in for Nav2's nav2_msgs: the NavigateToPose layout of Jazzy/Kilted, so that tests speak to the actor with a real Nav2's DDS type names. Never install it beside a real Nav2.</description>
  <maintainer email="raeupom@example.org">raeupom developers</maintainer>
  <license>MIT OR Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>geometry_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>action_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
