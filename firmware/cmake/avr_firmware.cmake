# AVR build of the firmware (included from firmware/CMakeLists.txt under the
# AVR toolchain): htetro-fw.elf, .hex, size print + budget check, `flash`.
set(HTETRO_FW_PORT "/dev/ttyACM0" CACHE STRING "serial port of the Mega for `flash`")

# No -mcall-prologues: its shared register save/restore routines cost
# ~5 % of the tick and link (ticks + link 0.2035 -> 0.1984 without it, the
# core median -635 cycles, outputs -1k) for 5.3 KB less flash; the flash
# budget has room (README, issue 12).
set(HTETRO_FW_AVR_OPTS -ffunction-sections -fdata-sections)
target_compile_options(htetro_fw_app PRIVATE ${HTETRO_FW_AVR_OPTS})

# The ICR-path transient mode (option HTETRO_FW_ICR_PATH, firmware/CMakeLists.txt):
# OFF by default in the image until its tick fits the board. Measured on the
# ATmega2560 (simavr, docs/avr_sim.md): FixedIcrPath's tick with the
# supervisor's slew costs 169k cycles median and up to ~990k (the slew's
# bisection) against the 320k-cycle tick period (20 ms at 16 MHz), so the
# mode misses ticks and the icr-path bench fails (an encoder fault after a
# late tick, 0/5 waypoints); and it takes ~50 KB of flash (image 150,566 B
# with it, against the 64 KB target HTETRO_FW_FLASH_TARGET). Without it the
# firmware refuses transient_mode = icr-path (link error OutOfRange).
target_compile_definitions(htetro_fw_app PUBLIC HTETRO_FW_ICR_PATH=$<BOOL:${HTETRO_FW_ICR_PATH}>)

add_executable(htetro-fw avr/main.cpp avr/avr_uart.cpp avr/avr_board.cpp avr/encoder_sampler.cpp)
# Link-time optimisation of the application, drivers and board code (avr-gcc 5.4's
# -flto, the static library archived by avr-gcc-ar): one program to inline and
# discard across files. Flash 122,506 -> 116,200 B; the bench faster throughout
# (ticks + link 0.1358 -> 0.1278) but the stack deeper (high water 672 -> 1,237 B:
# bigger frames inlined into the main loop; static RAM + stack 4.8 KB of 6 KB).
# The ISRs (ISR(): used, externally visible) and the naked / inline-asm
# multiplies survive it; the simavr tests run this ELF.
set_property(TARGET htetro_fw_app htetro-fw PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
set_target_properties(htetro-fw PROPERTIES SUFFIX ".elf")
target_link_libraries(htetro-fw PRIVATE htetro::warnings)
target_compile_options(htetro-fw PRIVATE ${HTETRO_FW_AVR_OPTS})
target_link_libraries(htetro-fw PRIVATE htetro_fw_app m)
# -mrelax: the linker turns each CALL / JMP whose target is within +-4 KB into
# RCALL / RJMP (2 bytes and a cycle less each; the vector table's JMPs stay):
# flash 124,036 -> 122,506 B, the bench's figures unchanged (ticks + link 0.1353).
target_link_options(htetro-fw PRIVATE -mrelax -Wl,--gc-sections -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/htetro-fw.map)
if(HTETRO_FW_ENCODER STREQUAL "AS5048A")
  target_compile_definitions(htetro-fw PRIVATE HTETRO_FW_ENCODER_AS5048A)
elseif(NOT HTETRO_FW_ENCODER STREQUAL "AMT20X")
  message(FATAL_ERROR "HTETRO_FW_ENCODER must be AMT20X or AS5048A")
endif()

set(HTETRO_FW_HEX ${CMAKE_BINARY_DIR}/bin/htetro-fw.hex)
add_custom_command(TARGET htetro-fw POST_BUILD
  COMMAND ${HTETRO_AVR_OBJCOPY} -O ihex -R .eeprom $<TARGET_FILE:htetro-fw> ${HTETRO_FW_HEX}
  COMMAND ${HTETRO_AVR_SIZE} $<TARGET_FILE:htetro-fw>
  COMMAND ${CMAKE_COMMAND} -DSIZE=${HTETRO_AVR_SIZE} -DELF=$<TARGET_FILE:htetro-fw>
          -DFLASH_BUDGET=${HTETRO_FW_FLASH_BUDGET} -DFLASH_TARGET=${HTETRO_FW_FLASH_TARGET}
          -DRAM_BUDGET=${HTETRO_FW_RAM_BUDGET}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_size.cmake
  BYPRODUCTS ${HTETRO_FW_HEX}
  COMMENT "htetro-fw: hex, size and budgets")

if(HTETRO_AVRDUDE)
  add_custom_target(flash
    COMMAND ${HTETRO_AVRDUDE} -patmega2560 -cwiring -P ${HTETRO_FW_PORT} -b115200 -D -Uflash:w:${HTETRO_FW_HEX}:i
    DEPENDS htetro-fw
    USES_TERMINAL
    COMMENT "flashing ${HTETRO_FW_HEX} to ${HTETRO_FW_PORT}")
else()
  add_custom_target(flash COMMAND ${CMAKE_COMMAND} -E echo "avrdude not found: install it (tools/install-deps.sh)"
                    COMMAND ${CMAKE_COMMAND} -E false)
endif()

# The fixed-point tick's test vectors for simavr (tests/avr/test_fixed_core_avr.cpp):
# the same core flags as the firmware.
add_executable(fixed-core-vectors ${PROJECT_SOURCE_DIR}/tests/avr/fixed_vectors_avr.cpp)
set_target_properties(fixed-core-vectors PROPERTIES SUFFIX ".elf")
target_link_libraries(fixed-core-vectors PRIVATE htetro::warnings)
target_compile_options(fixed-core-vectors PRIVATE ${HTETRO_FW_AVR_OPTS})
target_compile_definitions(fixed-core-vectors PRIVATE HTETRO_FIXED_VECTOR_CASES=500)
target_link_libraries(fixed-core-vectors PRIVATE htetro_core m)
# The ICR path's fixed-point tick's vectors (tests/avr/test_fixed_icr_avr.cpp).
add_executable(fixed-icr-vectors ${PROJECT_SOURCE_DIR}/tests/avr/icr_vectors_avr.cpp)
set_target_properties(fixed-icr-vectors PROPERTIES SUFFIX ".elf")
target_link_libraries(fixed-icr-vectors PRIVATE htetro::warnings htetro_core m)
target_compile_options(fixed-icr-vectors PRIVATE ${HTETRO_FW_AVR_OPTS})
target_compile_definitions(fixed-icr-vectors PRIVATE HTETRO_ICR_VECTOR_CASES=140)
