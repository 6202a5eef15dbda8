cmake_minimum_required(VERSION 3.16)
project(prec_learning)
find_package(catkin REQUIRED COMPONENTS roscpp std_msgs std_srvs diagnostic_updater prec_msgs prec_core prec_ros actionlib actionlib_msgs)
catkin_package()
# nodes/*.cpp become executables, test/*.test become rostests (see prec_flags.cmake).
prec_add_nodes_and_rostests(prec_core)

# The `prec` command-line tool: cli/main.cpp dispatches to subcommands that register
# themselves from cli/<command>.cpp, so each command lives in its own file.
file(GLOB PREC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(prec ${PREC_CLI_SOURCES})
target_link_libraries(prec prec_core)
# The installed config/ and data/ (src/CMakeLists.txt) are the last place `prec` looks.
target_compile_definitions(prec PRIVATE PREC_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}")
prec_set_flags(prec)
install(TARGETS prec RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Flag parsing has its own gtest (cli/flags.cpp is linked alone, without the commands).
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(prec_cli_flags_test test/cli_flags_test.cpp cli/flags.cpp TIMEOUT 60)
  target_link_libraries(prec_cli_flags_test prec_core gtest_main)
  # It also runs the built `prec` on every subcommand with a mistyped flag.
  add_dependencies(prec_cli_flags_test prec)
  target_compile_definitions(prec_cli_flags_test PRIVATE PREC_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
                             PREC_CLI="$<TARGET_FILE:prec>"
                             PREC_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../config")
  prec_set_flags(prec_cli_flags_test)

  # The SLURM executor of `prec suite run` on a single-node cluster: the test binary runs
  # under scripts/slurm-test-cluster, which starts munged, slurmctld and slurmd around it
  # (bounded in time) and stops them afterwards.
  catkin_add_executable_with_gtest(suite_slurm_test test/suite_slurm_test.cpp EXCLUDE_FROM_ALL)
  target_link_libraries(suite_slurm_test prec_core gtest_main)
  add_dependencies(suite_slurm_test prec)
  add_dependencies(tests suite_slurm_test)
  target_compile_definitions(suite_slurm_test PRIVATE PREC_CLI="$<TARGET_FILE:prec>"
                             PREC_TEST_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/..")
  prec_set_flags(suite_slurm_test)
  catkin_run_tests_target("gtest" suite_slurm_test "gtest-suite_slurm_test.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/../scripts/slurm-test-cluster -- $<TARGET_FILE:suite_slurm_test> --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/gtest-suite_slurm_test.xml"
    DEPENDENCIES suite_slurm_test)
endif()
