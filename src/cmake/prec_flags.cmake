# Shared compile flags for every PREC target (core, nodes, CLI).
# Warnings on and clean; -march=native because CI and deployment run on the same kind of
# machine (set PREC_NATIVE=OFF to build a portable binary).
option(PREC_NATIVE "Optimise for the build machine's CPU" ON)
function(prec_set_flags target)
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-deprecated-copy)
  # Eigen's float/double products go to OpenBLAS sgemm/dgemm. Set for every target alike:
  # mixing TUs with and without it would let the linker pick either GEMM kernel (ODR).
  target_compile_definitions(${target} PRIVATE EIGEN_USE_BLAS)
  if(PREC_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  if(NOT CMAKE_BUILD_TYPE OR CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -O3)
  endif()
endfunction()

# Node packages share one layout: nodes/<name>.cpp is the executable <name>, and
# test/*.test files are rostests that depend on every node of the package. Call this after
# catkin_package() with the libraries the nodes link to.
macro(prec_add_nodes_and_rostests)
  file(GLOB _prec_nodes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*.cpp)
  set(PREC_NODE_TARGETS)
  foreach(_src ${_prec_nodes})
    get_filename_component(_name ${_src} NAME_WE)
    add_executable(${_name} ${_src})
    target_include_directories(${_name} PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${_name} ${catkin_LIBRARIES} ${ARGN})
    add_dependencies(${_name} ${catkin_EXPORTED_TARGETS})
    prec_set_flags(${_name})
    list(APPEND PREC_NODE_TARGETS ${_name})
  endforeach()
  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    file(GLOB _prec_rostests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*.test)
    foreach(_t ${_prec_rostests})
      add_rostest(${_t} DEPENDENCIES ${PREC_NODE_TARGETS} ${PREC_EXTRA_TEST_DEPENDENCIES})
    endforeach()
  endif()
endmacro()
