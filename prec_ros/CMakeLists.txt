cmake_minimum_required(VERSION 3.16)
project(prec_ros)
find_package(catkin REQUIRED COMPONENTS roscpp prec_core)
# Header-only: node packages (prec_server, prec_sim, prec_learning) include <prec_ros/...>.
catkin_package(INCLUDE_DIRS include CATKIN_DEPENDS roscpp prec_core)
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(prec_ros_inline_callback_queue_test test/inline_callback_queue_test.cpp TIMEOUT 60)
  target_include_directories(prec_ros_inline_callback_queue_test PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(prec_ros_inline_callback_queue_test ${catkin_LIBRARIES} gtest_main)
  prec_set_flags(prec_ros_inline_callback_queue_test)
endif()
