<?xml version="1.0"?>
<package format="2">
  <name>prec_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions of the PREC node suite.</description>
  <maintainer email="team@prec-robotics.org">PREC team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>actionlib_msgs</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
</package>
