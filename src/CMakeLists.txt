cmake_minimum_required(VERSION 3.16)
project(prec_core LANGUAGES CXX C)

# The core never includes ROS headers: catkin is used only to export the library.
find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_library(MUJOCO_LIB mujoco REQUIRED)
find_library(SQLITE3_LIB sqlite3 REQUIRED)
find_library(OPENBLAS_LIB openblas REQUIRED)
find_package(benchmark QUIET)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/prec_flags.cmake)

catkin_package(
  INCLUDE_DIRS . ${EIGEN3_INCLUDE_DIR}
  LIBRARIES prec_core
  CFG_EXTRAS prec_flags.cmake)

# Every module folder contributes its .cpp files; tests (*_test.cpp) and benchmarks
# (*_bench.cpp) sit beside the code and are picked up by name, so adding a module
# touches nothing here.
set(PREC_MODULES util nn world data users learning eval deploy)
set(CORE_SOURCES)
foreach(mod ${PREC_MODULES})
  file(GLOB_RECURSE mod_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/*.cpp)
  list(FILTER mod_sources EXCLUDE REGEX "_(test|bench)\\.cpp$")
  list(APPEND CORE_SOURCES ${mod_sources})
endforeach()

add_library(prec_core ${CORE_SOURCES})
target_include_directories(prec_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(prec_core PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES} ${MUJOCO_LIB}
  ${SQLITE3_LIB} ${OPENBLAS_LIB} yaml-cpp Threads::Threads)
target_compile_definitions(prec_core PUBLIC PREC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/..")
prec_set_flags(prec_core)

if(CATKIN_ENABLE_TESTING)
  file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  foreach(src ${TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    catkin_add_gtest(${name} ${src} TIMEOUT 600)
    target_link_libraries(${name} prec_core gtest_main)
    prec_set_flags(${name})
  endforeach()
endif()

if(benchmark_FOUND)
  file(GLOB_RECURSE BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
  foreach(src ${BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} prec_core benchmark::benchmark)
    prec_set_flags(${name})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/prec_core)
  endforeach()
endif()
