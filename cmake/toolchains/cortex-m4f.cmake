# Cortex-M4 with its single-precision FPU (QEMU's mps2-an386): double is
# emulated in software.
set(HST_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(HST_TARGET_NAME cortex-m4f)
set(HST_QEMU_MACHINE mps2-an386 CACHE STRING "QEMU machine of the target")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
