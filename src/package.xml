<?xml version="1.0"?>
<package format="2">
  <name>prec_core</name>
  <version>0.1.0</version>
  <description>ROS-free C++17 core of the PREC node suite: networks, world, data, users, learning, eval, deploy.</description>
  <maintainer email="team@prec-robotics.org">PREC team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>eigen</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <test_depend>rosunit</test_depend>
</package>
