cmake_minimum_required(VERSION 3.16)
project(prec_server)
find_package(catkin REQUIRED COMPONENTS roscpp std_msgs std_srvs diagnostic_updater prec_msgs prec_core )
catkin_package()
# nodes/*.cpp become executables, test/*.test become rostests (see prec_flags.cmake).
prec_add_nodes_and_rostests(prec_core)
