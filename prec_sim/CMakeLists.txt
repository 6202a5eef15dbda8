cmake_minimum_required(VERSION 3.16)
project(prec_sim)
find_package(catkin REQUIRED COMPONENTS roscpp std_msgs std_srvs diagnostic_updater prec_msgs prec_core sensor_msgs visualization_msgs tf2_ros tf2_msgs geometry_msgs rosgraph_msgs)
catkin_package()
# nodes/*.cpp become executables, test/*.test become rostests (see prec_flags.cmake).
# The scripted-users rostest runs prec_server's collector.
set(PREC_EXTRA_TEST_DEPENDENCIES collector_node)
prec_add_nodes_and_rostests(prec_core)
