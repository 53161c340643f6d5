# Toolchain for the Arduino Mega 2560 (ATmega2560 at 16 MHz) with Debian's
# gcc-avr / avr-libc / binutils-avr.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)
set(HTETRO_AVR_MCU atmega2560 CACHE STRING "AVR part")
set(HTETRO_AVR_F_CPU 16000000UL CACHE STRING "CPU clock in Hz")

find_program(CMAKE_C_COMPILER avr-gcc REQUIRED)
find_program(CMAKE_CXX_COMPILER avr-g++ REQUIRED)
find_program(HTETRO_AVR_OBJCOPY avr-objcopy REQUIRED)
find_program(HTETRO_AVR_SIZE avr-size REQUIRED)
find_program(HTETRO_AVRDUDE avrdude)

set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

set(CMAKE_C_FLAGS_INIT "-mmcu=${HTETRO_AVR_MCU} -DF_CPU=${HTETRO_AVR_F_CPU}")
set(CMAKE_CXX_FLAGS_INIT "-mmcu=${HTETRO_AVR_MCU} -DF_CPU=${HTETRO_AVR_F_CPU} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-mmcu=${HTETRO_AVR_MCU}")
