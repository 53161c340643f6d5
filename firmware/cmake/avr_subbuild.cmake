# Native build: cross-build the AVR firmware as a sub-build into
# ${CMAKE_BINARY_DIR}/firmware-avr (option HTETRO_BUILD_AVR, when avr-gcc is
# installed), so every CI run builds it and enforces the budgets (the
# sub-build's post-build check fails the build; the ctest re-checks).
if(NOT HTETRO_BUILD_AVR)
  return()
endif()
find_program(HTETRO_FW_AVR_GCC avr-gcc)
find_program(HTETRO_FW_AVR_SIZE avr-size)
if(NOT HTETRO_FW_AVR_GCC OR NOT HTETRO_FW_AVR_SIZE)
  message(WARNING "avr-gcc/avr-size not found: the AVR firmware sub-build is skipped (run tools/install-deps.sh)")
  return()
endif()
include(ExternalProject)
set(HTETRO_FW_AVR_DIR ${CMAKE_BINARY_DIR}/firmware-avr)
ExternalProject_Add(htetro_fw_avr
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${HTETRO_FW_AVR_DIR}
  CMAKE_GENERATOR ${CMAKE_GENERATOR}
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/avr-toolchain.cmake
             -DCMAKE_BUILD_TYPE=MinSizeRel
             -DHTETRO_FW_ENCODER=${HTETRO_FW_ENCODER}
             -DHTETRO_FW_FLASH_BUDGET=${HTETRO_FW_FLASH_BUDGET}
             -DHTETRO_FW_FLASH_TARGET=${HTETRO_FW_FLASH_TARGET}
             -DHTETRO_FW_RAM_BUDGET=${HTETRO_FW_RAM_BUDGET}
             -DHTETRO_FW_ICR_PATH=${HTETRO_FW_ICR_PATH}
  BUILD_COMMAND ${CMAKE_COMMAND} --build ${HTETRO_FW_AVR_DIR} --target htetro-fw fixed-core-vectors fixed-icr-vectors
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON)

if(HTETRO_BUILD_TESTS)
  add_test(NAME firmware_avr_size_budget
           COMMAND ${CMAKE_COMMAND} -DSIZE=${HTETRO_FW_AVR_SIZE} -DELF=${HTETRO_FW_AVR_DIR}/bin/htetro-fw.elf
                   -DFLASH_BUDGET=${HTETRO_FW_FLASH_BUDGET} -DFLASH_TARGET=${HTETRO_FW_FLASH_TARGET}
                   -DRAM_BUDGET=${HTETRO_FW_RAM_BUDGET}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_size.cmake)
endif()
