<?xml version="1.0"?>
<package format="2">
  <name>prec_ros</name>
  <version>0.1.0</version>
  <description>Header-only glue between roscpp and prec_core shared by the node packages: a node's private parameters read as a prec::Config, and callback-queue helpers (busy-polling, inline delivery).</description>
  <maintainer email="team@prec-robotics.org">PREC team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>prec_core</depend>
  <depend>roscpp</depend>
  <test_depend>rostest</test_depend>
</package>
