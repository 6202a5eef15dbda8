cmake_minimum_required(VERSION 3.16)
project(prec_ros)
find_package(catkin REQUIRED COMPONENTS roscpp prec_core)
# Header-only: node packages (prec_server, prec_sim, prec_learning) include <prec_ros/...>.
catkin_package(INCLUDE_DIRS include CATKIN_DEPENDS roscpp prec_core)
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
