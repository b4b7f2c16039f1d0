# The bare-metal build (presets cortex-m4f and cortex-m7): the kernels a
# controller needs, core/ and the two solvers, from the same sources as the
# host build, and the harness that runs them under QEMU. Nothing else of
# the framework is built here; tests/architecture_test.cpp keeps these
# sources free of the host's libraries.
set(HST_EIGEN_INCLUDE_DIR /usr/include/eigen3 CACHE PATH "Eigen's headers (header-only)")

add_library(hst_kernels STATIC
  ${PROJECT_SOURCE_DIR}/core/cost.cpp
  ${PROJECT_SOURCE_DIR}/core/ocp.cpp
  ${PROJECT_SOURCE_DIR}/core/parameters.cpp
  ${PROJECT_SOURCE_DIR}/core/ukf.cpp
  ${PROJECT_SOURCE_DIR}/solvers/control_kernel.cpp
  ${PROJECT_SOURCE_DIR}/solvers/convergence_check.cpp
  ${PROJECT_SOURCE_DIR}/solvers/coordinate_newton.cpp
  ${PROJECT_SOURCE_DIR}/solvers/coordinate_sweep.cpp
)
target_include_directories(hst_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(hst_kernels SYSTEM PUBLIC ${HST_EIGEN_INCLUDE_DIR})
target_compile_options(hst_kernels PRIVATE -Wdouble-promotion)

add_executable(hst_target harness.cpp semihosting.cpp target_runtime.cpp)
# The firmware says which target it was built for (instance_blob.hpp's
# TargetBuild), so that the host refuses another target's ELF.
if(HST_TARGET_NAME STREQUAL "cortex-m4f")
  target_compile_definitions(hst_target PRIVATE HST_TARGET_BUILD=kCortexM4F)
elseif(HST_TARGET_NAME STREQUAL "cortex-m7")
  target_compile_definitions(hst_target PRIVATE HST_TARGET_BUILD=kCortexM7)
else()
  message(FATAL_ERROR "HST_TARGET_NAME (set by the toolchain file) is not a target: '${HST_TARGET_NAME}'")
endif()
target_link_libraries(hst_target PRIVATE hst_kernels)
target_link_options(hst_target PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -Wl,--wrap=_malloc_r)
set_target_properties(hst_target PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
