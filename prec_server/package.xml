<?xml version="1.0"?>
<package format="2">
  <name>prec_server</name>
  <version>0.1.0</version>
  <description>Preference-collector and policy-server nodes.</description>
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
  <depend>visualization_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>

  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
