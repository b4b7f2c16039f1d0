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
# Eigen's temporaries on the stack, as on Linux: newlib declares no alloca
# macro for Eigen to find, and without one they are malloc'd (the float
# stationarity check's at N > 10 would allocate in every step).
target_compile_definitions(hst_kernels PUBLIC EIGEN_ALLOCA=__builtin_alloca)

# The firmware says which target it was built for (instance_blob.hpp's
# TargetBuild), so that the host refuses another target's ELF.
if(HST_TARGET_NAME STREQUAL "cortex-m4f")
  set(HST_TARGET_BUILD kCortexM4F)
elseif(HST_TARGET_NAME STREQUAL "cortex-m7")
  set(HST_TARGET_BUILD kCortexM7)
else()
  message(FATAL_ERROR "HST_TARGET_NAME (set by the toolchain file) is not a target: '${HST_TARGET_NAME}'")
endif()

# A firmware: its main source, the runtime and the kernels, linked for the
# MPS2 boards' memory map.
function(hst_firmware name main_source)
  add_executable(${name} ${main_source} semihosting.cpp target_runtime.cpp)
  target_compile_definitions(${name} PRIVATE HST_TARGET_BUILD=${HST_TARGET_BUILD})
  target_link_libraries(${name} PRIVATE hst_kernels)
  target_link_options(${name} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -Wl,--wrap=_malloc_r)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf"
                        LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
endfunction()

hst_firmware(hst_target harness.cpp)  # the solvers on a problem set

# The controller in the loop (pil_link.hpp): one firmware per configuration,
# as a deployed controller would be built, holding only its solver in its
# precision. The M4F's are in single precision alone: its FPU has no double.
# projected_newton's firmware holds fixed-size storage for N <= 10; its
# _long one, storage allocated at the set-up for N <= 20.
if(HST_TARGET_NAME STREQUAL "cortex-m4f")
  set(HST_CONTROLLER_PRECISIONS single)
else()
  set(HST_CONTROLLER_PRECISIONS single double)
endif()
foreach(solver projected_newton coordinate_newton)
  foreach(precision ${HST_CONTROLLER_PRECISIONS})
    set(name hst_controller_${solver}_${precision})
    hst_firmware(${name} controller.cpp)
    # instance_blob.hpp's TargetSolver: 1 projected_newton, 0 coordinate_newton.
    target_compile_definitions(${name} PRIVATE
      HST_CONTROLLER_SOLVER=$<STREQUAL:${solver},projected_newton>
      HST_CONTROLLER_SINGLE=$<STREQUAL:${precision},single> HST_CONTROLLER_LONG=0)
    if(solver STREQUAL "projected_newton")
      hst_firmware(${name}_long controller.cpp)
      target_compile_definitions(${name}_long PRIVATE HST_CONTROLLER_SOLVER=1
        HST_CONTROLLER_SINGLE=$<STREQUAL:${precision},single> HST_CONTROLLER_LONG=1)
    endif()
  endforeach()
endforeach()
# arm-none-eabi-gcc 12 inlines FaceBorder::correct into the kernel's step
# and then takes Eigen's fixed-capacity vector, filled element by element
# before its use, for uninitialised (a false positive).
set_source_files_properties(controller.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
