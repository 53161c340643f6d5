# Arduino Mega 2560 firmware (issue 4), docs/firmware.md.
#
#  - htetro_fw_app: the application and drivers against the HAL interfaces
#    (static library; native and AVR);
#  - native only: htetro_fw_fakes, HAL fakes with test-side setters (tests,
#    firmware-in-the-loop simulator), and the AVR sub-build (ExternalProject
#    into ${CMAKE_BINARY_DIR}/firmware-avr) with a size-budget ctest;
#  - AVR only (toolchain cmake/avr-toolchain.cmake): htetro-fw.elf/.hex,
#    size print, budget check, `flash` target.

# Flash: the build fails past what the chip holds (256 KB less the Mega's
# 8 KB bootloader section); the project's own target (64 KB, docs/firmware.md)
# is a figure the size check prints, a benchmark rather than a gate.
set(HTETRO_FW_FLASH_BUDGET 253952 CACHE STRING "firmware flash limit: the ATmega2560 under its bootloader [bytes]")
set(HTETRO_FW_FLASH_TARGET 65536 CACHE STRING "firmware flash target, printed by the size check [bytes]")
set(HTETRO_FW_RAM_BUDGET 4096 CACHE STRING "firmware static RAM (data + bss) budget [bytes]")
set(HTETRO_FW_ENCODER "AMT20X" CACHE STRING "steering encoder: AMT20X (default) or AS5048A")
set_property(CACHE HTETRO_FW_ENCODER PROPERTY STRINGS AMT20X AS5048A)
# The ICR-path transient mode (app/icr_path_tick.hpp) in the AVR image: OFF
# by default there (avr_firmware.cmake says why); the native library always
# has it (SITL, tests, `htetro sim`). Passed on to the AVR sub-build.
option(HTETRO_FW_ICR_PATH "build the ICR-path transient mode into the AVR firmware image" OFF)

add_library(htetro_fw_app STATIC
  hal/probe.cpp
  drivers/roboclaw_packet.cpp
  drivers/roboclaw_engine.cpp
  drivers/amt20x.cpp
  drivers/as5048a.cpp
  drivers/calibration.cpp
  drivers/debouncer.cpp
  drivers/units.cpp
  app/config.cpp
  app/shape_lock.cpp
  app/hinge_mover.cpp
  app/transform.cpp
  app/supervisor.cpp
  app/motor_bus.cpp
  app/core_controller.cpp
  app/icr_path_tick.cpp
  app/firmware.cpp
  app/commands.cpp
  app/params.cpp
  app/param_store.cpp
  app/link_server.cpp
)
target_include_directories(htetro_fw_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(htetro_fw_app PUBLIC htetro_core)
target_link_libraries(htetro_fw_app PRIVATE htetro::warnings htetro::conversion_warnings)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/avr_firmware.cmake)
  return()
endif()

# The native library: the ICR-path mode built (the AVR image: avr_firmware.cmake).
target_compile_definitions(htetro_fw_app PUBLIC HTETRO_FW_ICR_PATH=1)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/avr_subbuild.cmake)
