<?xml version="1.0"?>
<package format="2">
  <name>prec_learning</name>
  <version>0.1.0</version>
  <description>Learner node (actionlib) and the prec command-line tool.</description>
  <maintainer email="team@prec-robotics.org">PREC team</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>prec_core</depend>
  <depend>prec_ros</depend>
  <depend>prec_msgs</depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_updater</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <test_depend>rostest</test_depend>
</package>
