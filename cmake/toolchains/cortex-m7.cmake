# Cortex-M7 with its double-precision FPU (QEMU's mps2-an500).
set(HST_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
set(HST_TARGET_NAME cortex-m7)
set(HST_QEMU_MACHINE mps2-an500 CACHE STRING "QEMU machine of the target")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
