# Compiles and links SOURCE for the ATmega2560 and prints its size
# (text = flash, data + bss = static RAM). Inputs: AVR_GXX, INCLUDE_DIR, SOURCE, WORK_DIR.
file(MAKE_DIRECTORY ${WORK_DIR})
set(FLAGS -std=c++14 -mmcu=atmega2560 -Os -Wall -Wextra -Werror -Wshadow -fno-exceptions -fno-rtti
          -ffunction-sections -fdata-sections -Wl,--gc-sections)
execute_process(COMMAND ${AVR_GXX} ${FLAGS} -I${INCLUDE_DIR} ${SOURCE} -o ${WORK_DIR}/footprint.elf -lm
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "link footprint program does not build for atmega2560:\n${err}")
endif()
get_filename_component(bindir ${AVR_GXX} DIRECTORY)
find_program(AVR_SIZE avr-size HINTS ${bindir})
if(AVR_SIZE)
  execute_process(COMMAND ${AVR_SIZE} ${WORK_DIR}/footprint.elf OUTPUT_VARIABLE size)
  message(STATUS "link footprint on atmega2560 (includes avr-libc float code):\n${size}")
  # Constant tables must stay in flash: avr-gcc puts .rodata in SRAM.
  string(REGEX MATCH "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" m "${size}")
  if(CMAKE_MATCH_2 GREATER 0)
    message(FATAL_ERROR "link code puts ${CMAKE_MATCH_2} bytes of constants in SRAM (.data); expected 0")
  endif()
endif()
