cmake_minimum_required(VERSION 3.16)
project(prec_sim)
find_package(catkin REQUIRED COMPONENTS roscpp std_msgs std_srvs diagnostic_updater prec_msgs prec_core prec_ros sensor_msgs visualization_msgs tf2_ros tf2_msgs geometry_msgs rosgraph_msgs nodelet pluginlib)
catkin_package(LIBRARIES prec_sim_nodelets)
# The sim node as a library: the prec_sim/SimNodelet plugin (nodelet_plugins.xml) and the
# sim_node executable share it.
add_library(prec_sim_nodelets src/sim_node.cpp src/sim_nodelet.cpp)
target_include_directories(prec_sim_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(prec_sim_nodelets ${catkin_LIBRARIES} prec_core)
add_dependencies(prec_sim_nodelets ${catkin_EXPORTED_TARGETS})
prec_set_flags(prec_sim_nodelets)
# nodes/*.cpp become executables, test/*.test become rostests (see prec_flags.cmake).
# The scripted-users rostest runs prec_server's collector.
set(PREC_EXTRA_TEST_DEPENDENCIES collector_node)
prec_add_nodes_and_rostests(prec_sim_nodelets prec_core)
