cmake_minimum_required(VERSION 3.16)
project(prec_server)
find_package(catkin REQUIRED COMPONENTS roscpp std_msgs std_srvs diagnostic_updater prec_msgs prec_core prec_ros visualization_msgs nodelet pluginlib)
catkin_package(LIBRARIES prec_server_nodelets)
# The policy server as a library: the prec_server/PolicyServerNodelet plugin
# (nodelet_plugins.xml) and the policy_server_node executable share it.
add_library(prec_server_nodelets src/policy_server.cpp src/policy_server_nodelet.cpp)
target_include_directories(prec_server_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(prec_server_nodelets ${catkin_LIBRARIES} prec_core)
add_dependencies(prec_server_nodelets ${catkin_EXPORTED_TARGETS})
prec_set_flags(prec_server_nodelets)
# nodes/*.cpp become executables, test/*.test become rostests (see prec_flags.cmake).
# The policy-server rostests train their bundle with the prec CLI.
set(PREC_EXTRA_TEST_DEPENDENCIES prec)
prec_add_nodes_and_rostests(prec_server_nodelets prec_core)
